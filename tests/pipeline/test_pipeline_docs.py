"""docs/pipeline.md: its Python example runs as written and plans a consistent trajectory."""

from __future__ import annotations

import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[2] / "docs" / "pipeline.md"


def test_the_python_example_of_the_pipeline_page_runs(tmp_path, monkeypatch, capsys):
    blocks = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)
    assert blocks, "docs/pipeline.md has no Python example"
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        exec(compile(block, str(DOC), "exec"), {"__name__": "docs_pipeline"})
    out = capsys.readouterr().out
    assert "PourIn: 5 pieces" in out
    assert "on panda in panda_pour.yaml" in out
    assert "verify: consistent = True" in out
