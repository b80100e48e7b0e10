"""The stratgraph language server (pygls, stdio): one analysis per document version,
published as diagnostics on every change and shared by the other features."""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from stratgraph_cli import __version__
from stratgraph_cli.diagnostics import Span
from stratgraph_cli.errors import InputError
from stratgraph_cli.files import standard_input
from stratgraph_cli.lsp.analysis import Analyser, Analysis
from stratgraph_cli.lsp.completion import completions
from stratgraph_cli.lsp.diagnostics import lsp_diagnostics
from stratgraph_cli.lsp.formatting import formatted
from stratgraph_cli.lsp.hover import hover_text
from stratgraph_cli.lsp.navigation import definition, outline
from stratgraph_cli.lsp.positions import client_position, span_range
from stratgraph_cli.lsp.transport import BoundedInput, quiet_logs, refusal

SYMBOL_KINDS = {"use": types.SymbolKind.Namespace, "strategy": types.SymbolKind.Function,
                "start": types.SymbolKind.Event, "target": types.SymbolKind.Event, "node": types.SymbolKind.Variable,
                "arc": types.SymbolKind.Operator}


class StrategyServer(LanguageServer):
    """A LanguageServer that keeps the latest :class:`Analysis` of every open document."""

    def __init__(self) -> None:
        super().__init__("stratgraph", __version__)
        self.analyser = Analyser()
        self.analyses: dict[str, tuple[int | None, Analysis]] = {}

    def analysis(self, uri: str, fresh: bool = False) -> Analysis:
        """The analysis of the document's current text (recompiled when it changed, or ``fresh``)."""
        doc = self.workspace.get_text_document(uri)
        cached = self.analyses.get(uri)
        if not fresh and cached is not None and cached[0] == doc.version and cached[1].text == doc.source:
            return cached[1]
        analysis = self.analyser.analyse(doc.source, to_fs_path(uri) or uri)
        self.analyses[uri] = (doc.version, analysis)
        return analysis

    def publish(self, uri: str, fresh: bool = False) -> None:
        doc = self.workspace.get_text_document(uri)
        analysis = self.analysis(uri, fresh)
        found = lsp_diagnostics(analysis.result.diagnostics, analysis.path, doc.lines, self.workspace.position_codec)
        self.text_document_publish_diagnostics(
            types.PublishDiagnosticsParams(uri=uri, diagnostics=found, version=doc.version))

    def lines(self, uri: str) -> list[str]:
        return self.workspace.get_text_document(uri).lines

    def location(self, span: Span) -> types.Location:
        """An LSP location of ``span`` in any file (open or on disk)."""
        uri = from_fs_path(str(Path(span.path).resolve()))
        try:
            lines = self.lines(uri) if uri in self.workspace.text_documents else \
                Path(span.path).read_text(encoding="utf-8").splitlines(True)
        except (OSError, UnicodeDecodeError):
            lines = []
        return types.Location(uri=uri, range=span_range(span, lines, self.workspace.position_codec))


def make_server() -> StrategyServer:
    """The server with every feature registered."""
    server = StrategyServer()

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: StrategyServer, params: types.DidOpenTextDocumentParams) -> None:
        ls.publish(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: StrategyServer, params: types.DidChangeTextDocumentParams) -> None:
        ls.publish(params.text_document.uri)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: StrategyServer, params: types.DidSaveTextDocumentParams) -> None:
        ls.publish(params.text_document.uri, fresh=True)  # files it uses may have changed too

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: StrategyServer, params: types.DidCloseTextDocumentParams) -> None:
        ls.analyses.pop(params.text_document.uri, None)
        ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=params.text_document.uri,
                                                                            diagnostics=[]))

    def _at(ls: StrategyServer, params):
        analysis = ls.analysis(params.text_document.uri)
        line, col = client_position(params.position, ls.lines(params.text_document.uri), ls.workspace.position_codec)
        return analysis, analysis.at(line, col)

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    def hover(ls: StrategyServer, params: types.HoverParams) -> types.Hover | None:
        analysis, occurrence = _at(ls, params)
        text = hover_text(analysis, occurrence) if occurrence is not None else None
        if text is None:
            return None
        return types.Hover(contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
                           range=span_range(occurrence.name.span, ls.lines(params.text_document.uri),
                                            ls.workspace.position_codec))

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    def goto_definition(ls: StrategyServer, params: types.DefinitionParams) -> types.Location | None:
        analysis, occurrence = _at(ls, params)
        span = definition(analysis, occurrence) if occurrence is not None else None
        return ls.location(span) if span is not None else None

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def document_symbols(ls: StrategyServer, params: types.DocumentSymbolParams) -> list[types.DocumentSymbol]:
        lines, codec = ls.lines(params.text_document.uri), ls.workspace.position_codec

        def symbol(entry) -> types.DocumentSymbol:
            name, kind, span, name_span, children = entry
            return types.DocumentSymbol(name=name, kind=SYMBOL_KINDS[kind], range=span_range(span, lines, codec),
                                        selection_range=span_range(name_span, lines, codec),
                                        children=[symbol(c) for c in children] or None)

        return [symbol(entry) for entry in outline(ls.analysis(params.text_document.uri))]

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    def formatting(ls: StrategyServer, params: types.DocumentFormattingParams) -> list[types.TextEdit] | None:
        doc = ls.workspace.get_text_document(params.text_document.uri)
        text, refused = formatted(doc.source, to_fs_path(doc.uri) or doc.uri)
        if refused is not None:
            ls.window_show_message(types.ShowMessageParams(type=types.MessageType.Warning, message=refused))
            return None
        if text == doc.source:
            return []
        end = doc.client_position_at_offset(len(doc.source)) if doc.source else types.Position(0, 0)
        return [types.TextEdit(range=types.Range(types.Position(0, 0), end), new_text=text)]

    @server.feature(types.TEXT_DOCUMENT_COMPLETION, types.CompletionOptions(trigger_characters=[".", " ", ":"]))
    def completion(ls: StrategyServer, params: types.CompletionParams) -> types.CompletionList:
        doc = ls.workspace.get_text_document(params.text_document.uri)
        line, col = client_position(params.position, doc.lines, ls.workspace.position_codec)
        items = completions(ls.analysis(params.text_document.uri), doc.source, line, col)
        return types.CompletionList(is_incomplete=False, items=items)

    return server


def serve() -> None:
    """Run the server on standard input and output until the client exits; a message over
    the size limit stops it with an InputError (exit 2)."""
    quiet_logs()
    stdin = BoundedInput(standard_input())
    make_server().start_io(stdin=stdin)
    if stdin.refused is not None:
        raise InputError(refusal(stdin.refused))
