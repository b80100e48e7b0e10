"""The language server over stdio: what ``lsp`` runs (pygls, the ``lsp`` extra; docs/editor.md)."""

from stratgraph_cli.lsp import load_server

__all__ = ["load_server"]
