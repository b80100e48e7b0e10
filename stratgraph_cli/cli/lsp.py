"""``stratgraph lsp``: the language server of ``.sg`` files on standard input and output.

Needs the ``lsp`` extra (``pip install 'stratgraph[lsp]'``): pygls is imported only here.
"""

from __future__ import annotations

from stratgraph_cli.cli.app import app
from stratgraph_cli.errors import InputError


@app.command()
def lsp() -> None:
    """Serve the Language Server Protocol over stdio (diagnostics, hover, definitions, outline, fmt, completion)."""
    from stratgraph_cli.pipeline.jobs.lsp import load_server

    try:
        serve = load_server()
    except ImportError as exc:
        raise InputError(f"the language server needs pygls ({exc.name} is missing): "
                         "pip install 'stratgraph[lsp]'") from None
    serve()
