"""The compiled dense search: it resumes across chunks and array growth, exactly."""

from __future__ import annotations

import numpy as np

from stratgraph_cli.temporal import dense_driver
from stratgraph_cli.temporal.decision import decide
from stratgraph_cli.temporal.numba_cache import cache_dir
from stratgraph_cli.temporal.random_dtp import stergiou_koubarakis
from stratgraph_cli.temporal.z3_oracle import z3_consistent


def test_compiled_search_resumes_across_chunks_and_nogood_growth(monkeypatch):
    """The compiled dense search returns to Python every few steps (for the timeout) and
    whenever its nogood arrays or reason pool are full; each call continues the same
    search, so a run in one-step chunks from one-entry arrays gives the same answer,
    counts and core."""
    rng = np.random.default_rng(42)
    problems = [stergiou_koubarakis(rng, 20, ratio * 20) for ratio in (5, 6, 6, 7, 8)]
    reference = [decide(problem, minimise_core=False, engine="compiled") for problem in problems]
    for name in ("FIRST_CHUNK", "NOGOODS", "LITERALS", "REASONS"):
        monkeypatch.setattr(dense_driver.DenseSearch, name, 1)
    for problem, ref in zip(problems, reference):
        chunked = decide(problem, minimise_core=False, engine="compiled")
        assert (chunked.status, chunked.core, chunked.assignment, chunked.stats) == \
            (ref.status, ref.core, ref.assignment, ref.stats)
        assert chunked.consistent == z3_consistent(problem)
    assert sum(ref.stats["conflicts"] for ref in reference) > 50  # many nogoods learned, arrays grown


def test_machine_code_is_cached_in_the_users_cache_folder(monkeypatch, tmp_path):
    import os

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_dir() == tmp_path / "stratgraph" / "numba"
    # this process configured numba when it loaded the search: the folder is in use
    assert os.environ.get("NUMBA_CACHE_DIR")
    import numba

    assert numba.config.CACHE_DIR == os.environ["NUMBA_CACHE_DIR"]


def test_a_compiled_run_marks_the_cache_warm(monkeypatch, tmp_path):
    from stratgraph_cli.temporal import numba_cache

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))  # the marker's folder (numba keeps its own)
    assert not numba_cache.is_warm()
    decide(stergiou_koubarakis(np.random.default_rng(1), 10, 40), engine="compiled")
    assert numba_cache.is_warm()


def _hard_problem() -> dict:
    """40 variables, 240 ternary disjunctions: more than the Python search's first budget."""
    import random

    rng = random.Random(1)
    constraints = []
    for _ in range(240):
        disjuncts = []
        for _ in range(3):
            a, b = rng.sample(range(40), 2)
            lo = rng.randint(-50, 50)
            disjuncts.append({"from": f"v{a}", "to": f"v{b}", "lo": lo, "hi": lo + rng.randint(0, 20)})
        constraints.append({"kind": "arc", "disjuncts": disjuncts})
    return {"variables": [f"v{i}" for i in range(40)], "constraints": constraints}


def test_a_cold_cache_is_not_compiled_into_against_a_short_timeout(tmp_path):
    """Compiling the search takes tens of seconds; with 4 s and nothing cached the Python
    search goes on to the deadline instead (it took 24 s when it compiled)."""
    import json
    import os
    import subprocess
    import sys
    import time

    source = tmp_path / "hard.json"
    source.write_text(json.dumps(_hard_problem()))
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path / "cache")
    started = time.monotonic()
    run = subprocess.run([sys.executable, "-m", "stratgraph_cli", "tcsp", str(source), "--timeout", "4"],
                         capture_output=True, text=True, env=env, timeout=120)
    elapsed = time.monotonic() - started
    assert run.returncode in (0, 1) and "Traceback" not in run.stderr, run.stderr
    assert not list((tmp_path / "cache").rglob("*.nbi"))  # nothing was compiled
    assert elapsed < 15.0
