"""Go to definition (sub-strategies across files, object types, regions and frames in the
knowledge base, parameters, nodes) and the document outline."""

import pytest
from lsprotocol import types

from lsp_session import OBJECTS, STRATEGIES, open_document, position_of, uri_of

pytestmark = pytest.mark.asyncio(loop_scope="module")
POUR_IN = STRATEGIES / "pour_in.sg"
POWERFUL = STRATEGIES / "powerful_pouring.sg"
FIG1 = STRATEGIES / "fig1_example.sg"


async def definition_of(client, path, needle: str, offset: int = 0, occurrence: int = 0):
    text = path.read_text(encoding="utf-8")
    await open_document(client, path)
    result = await client.text_document_definition_async(types.DefinitionParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(path)),
        position=position_of(text, needle, offset, occurrence)))
    if isinstance(result, list):
        assert len(result) == 1
        result = result[0]
    return result


def text_at(location: types.Location, path) -> str:
    assert location.uri == uri_of(path)
    line = path.read_text(encoding="utf-8").splitlines()[location.range.start.line]
    return line[location.range.start.character:location.range.end.character]


async def test_a_call_goes_to_the_strategy_in_the_same_file(client):
    found = await definition_of(client, POUR_IN, ": BringOver", offset=2)
    assert text_at(found, POUR_IN) == "BringOver"
    assert found.range.start.line == POUR_IN.read_text().splitlines().index(
        "strategy BringOver(bottle: Bottle, cup: Cup) {")


async def test_a_used_strategy_goes_to_the_file_it_comes_from(client):
    text = POWERFUL.read_text(encoding="utf-8")
    used = next(line for line in text.splitlines() if line.startswith("use ") and ".sg" in line)
    name = used.split()[1].rstrip(",")
    found = await definition_of(client, POWERFUL, used, offset=len("use "))
    assert text_at(found, STRATEGIES / used.split('"')[1]) == name


async def test_an_object_type_goes_to_its_knowledge_base_file(client):
    found = await definition_of(client, POUR_IN, "cup: Cup", offset=len("cup: "))
    assert text_at(found, OBJECTS / "cup.yaml") == "name"


async def test_a_named_region_goes_to_its_entry_in_the_type(client):
    found = await definition_of(client, POUR_IN, "in cup.opening", offset=len("in cup."))
    cup = OBJECTS / "cup.yaml"
    assert text_at(found, cup) == "opening"
    assert cup.read_text().splitlines()[found.range.start.line].lstrip().startswith("opening: {type: Cylinder")


async def test_a_frame_goes_to_its_entry_in_the_type(client):
    found = await definition_of(client, FIG1, "at box.top", offset=len("at box."))
    box = OBJECTS / "box.yaml"
    assert text_at(found, box) == "top"
    assert box.read_text().splitlines()[found.range.start.line].lstrip().startswith("top: {xyz")


async def test_a_subject_goes_to_its_parameter_and_a_node_to_its_declaration(client):
    text = POUR_IN.read_text(encoding="utf-8")
    found = await definition_of(client, POUR_IN, "bottle.q in Cone(a0 = 70 deg")
    assert text_at(found, POUR_IN) == "bottle"
    assert "strategy PourIn(" in text.splitlines()[found.range.start.line]
    found = await definition_of(client, POUR_IN, "above -> tilted")
    assert text.splitlines()[found.range.start.line].strip().startswith("node above, tilted")


async def test_the_outline_lists_uses_strategies_nodes_and_arcs(client):
    await open_document(client, POUR_IN)
    symbols = await client.text_document_document_symbol_async(types.DocumentSymbolParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(POUR_IN))))
    names = [s.name for s in symbols]
    assert names == ['use Cup, Bottle from "objects"', "BringOver(bottle: Bottle, cup: Cup)",
                     "ErectAndReturn(bottle: Bottle, cup: Cup)", "PourIn(bottle: Bottle, cup: Cup)"]
    pour = symbols[-1]
    assert pour.kind == types.SymbolKind.Function
    children = [c.name for c in pour.children]
    assert children == ["s", "t", "above", "tilted", "s -> above : BringOver", "above -> tilted",
                        "tilted -> t : ErectAndReturn"]
    lines = POUR_IN.read_text().splitlines()
    assert lines[pour.selection_range.start.line].startswith("strategy PourIn")
    assert lines[pour.range.end.line] == "}"
