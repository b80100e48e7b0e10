"""The language server of ``.sg`` files (``stratgraph lsp``, on pygls): diagnostics as you
type, hover, go to definition, document symbols, formatting and completion."""

from collections.abc import Callable


def load_server() -> Callable[[], None]:
    """The function serving the language server over stdio (imports pygls, the ``lsp``
    extra: ImportError without it)."""
    from stratgraph_cli.lsp.server import serve

    return serve
