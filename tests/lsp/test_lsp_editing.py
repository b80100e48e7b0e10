"""Formatting (the ``fmt`` formatter) and completion while typing."""

import pytest
from lsprotocol import types

from lsp_session import STRATEGIES, change_document, open_document, uri_of
from stratgraph_cli.lang.formatter import format_source
from stratgraph_cli.model.units import UNITS

pytestmark = pytest.mark.asyncio(loop_scope="module")
MESSY = 'use Cup from "objects"\nstrategy  Lift( cup:Cup ){start s   target t\n  s->t [0 s,5 s]{ cup.r in Sphere(r0=0 mm,r1=5 mm) at world }}\n'


async def test_formatting_gives_the_fmt_layout(client, tmp_path):
    path = tmp_path / "messy.sg"
    await open_document(client, path, MESSY)
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(path)),
        options=types.FormattingOptions(tab_size=4, insert_spaces=True)))
    assert len(edits) == 1 and edits[0].range.start == types.Position(0, 0)
    assert edits[0].new_text == format_source(MESSY, str(path)) != MESSY


async def test_formatting_a_canonical_file_changes_nothing(client):
    path = STRATEGIES / "pour_in.sg"
    await open_document(client, path)
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(path)),
        options=types.FormattingOptions(tab_size=4, insert_spaces=True)))
    assert list(edits) == []


async def test_formatting_a_file_with_a_syntax_error_changes_nothing_and_says_why(client, tmp_path):
    path = tmp_path / "broken.sg"
    await open_document(client, path, MESSY.replace("start s", "start s ->"))
    client.messages.clear()
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(path)),
        options=types.FormattingOptions(tab_size=4, insert_spaces=True)))
    assert edits is None
    assert [m.message for m in client.messages] == ["stratgraph: not formatted: the file has syntax errors"]


async def complete(client, tmp_path, text: str) -> dict[str, types.CompletionItem]:
    """Completion at the end of ``text``, typed into an open document."""
    path = tmp_path / "typing.sg"
    await open_document(client, path, 'use Cup from "objects"\n')
    await change_document(client, path, text, version=2)
    lines = text.split("\n")
    result = await client.text_document_completion_async(types.CompletionParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(path)),
        position=types.Position(line=len(lines) - 1, character=len(lines[-1]))))
    items = result.items if isinstance(result, types.CompletionList) else result
    return {item.label: item for item in items}


HEAD = 'use Cup, Bottle from "objects"\nstrategy Pour(cup: Cup, bottle: Bottle) {\n    start s\n    target t\n    s -> t {\n'


async def test_after_a_subject_its_regions_frames_and_quantities(client, tmp_path):
    items = await complete(client, tmp_path, HEAD + "        bottle.opening.r in cup.")
    assert {"opening", "handle", "grasp", "r", "q", "theta"} <= set(items)
    assert items["opening"].kind == types.CompletionItemKind.Field
    assert items["handle"].kind == types.CompletionItemKind.Property


async def test_after_a_frame_the_quantities(client, tmp_path):
    items = await complete(client, tmp_path, HEAD + "        bottle.opening.")
    assert set(items) == {"r", "q", "v", "f", "theta"}


async def test_after_a_number_the_units(client, tmp_path):
    items = await complete(client, tmp_path, HEAD + "        cup.r in Sphere(r0 = 30 ")
    assert set(items) == set(UNITS)


async def test_after_in_the_region_kinds_as_snippets(client, tmp_path):
    items = await complete(client, tmp_path, HEAD + "        cup.q in ")
    assert {"Sphere", "Cube", "Cone", "Cylinder", "cup", "bottle"} <= set(items)
    cone = items["Cone"]
    assert cone.insert_text_format == types.InsertTextFormat.Snippet
    assert cone.insert_text.startswith("Cone(a0 = ${1} deg, a1 = ${2} deg, h = ${3}")


async def test_inside_a_region_its_missing_parameters(client, tmp_path):
    items = await complete(client, tmp_path, HEAD + "        cup.r in Cylinder(r0 = 0 mm, ")
    assert set(items) == {"r1", "h"}


async def test_in_a_use_the_knowledge_base_types_and_elsewhere_keywords(client, tmp_path):
    items = await complete(client, tmp_path, "use Cup, ")
    assert {"Cup", "Bottle", "Mug", "Table"} <= set(items)
    items = await complete(client, tmp_path, HEAD + "    ")
    assert {"node", "cond", "start", "target", "priority", "when"} <= set(items)
    assert items["node"].kind == types.CompletionItemKind.Keyword
