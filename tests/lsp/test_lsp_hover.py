"""Hover: a region's kind and parameters with units, an object type's regions and frames,
a sub-strategy's signature, a node's constraints."""

import pytest
from lsprotocol import types

from lsp_session import STRATEGIES, open_document, position_of, uri_of

pytestmark = pytest.mark.asyncio(loop_scope="module")
POUR_IN = STRATEGIES / "pour_in.sg"
TEXT = POUR_IN.read_text(encoding="utf-8")


async def hover(client, needle: str, offset: int = 0, occurrence: int = 0) -> str | None:
    await open_document(client, POUR_IN)
    result = await client.text_document_hover_async(types.HoverParams(
        text_document=types.TextDocumentIdentifier(uri=uri_of(POUR_IN)),
        position=position_of(TEXT, needle, offset, occurrence)))
    if result is None:
        return None
    assert result.contents.kind == types.MarkupKind.Markdown
    return result.contents.value


async def test_a_shaped_region_shows_its_parameters_with_units(client):
    text = await hover(client, "Sphere(r0 = 0 mm, r1 = 20 mm", offset=2)
    assert "**Sphere**" in text and "bottle.r" in text and "position" in text
    assert "`r0` = 0 mm: inner radius" in text and "`r1` = 20 mm: outer radius" in text
    assert "mm, cm, m" in text and "placed at start(bottle) (where it was at the start)" in text


async def test_a_clearance_shows_its_distance_on_the_body(client):
    text = await hover(client, "Clearance(d = 150 mm", offset=2)
    assert "**Clearance**" in text and "not of Table I" in text and "`cup`" in text and "(body)" in text
    assert "`d` = 150 mm: least distance of the body to every obstacle" in text and "mm, cm, m" in text


async def test_a_cone_on_an_orientation_takes_angles_and_a_plain_height(client):
    text = await hover(client, "Cone(a0 = 0 deg, a1 = 20 deg")
    assert "`a0` = 0 deg" in text and "deg, rad" in text
    assert "`h` = 1: height — a plain number" in text


async def test_a_named_region_shows_its_kind_parameters_and_frame(client):
    text = await hover(client, "in cup.opening", offset=len("in cup."))
    assert "Cylinder(r0 = 0 mm, r1 = 35 mm, h = 150 mm) at cup.opening" in text


async def test_an_object_type_shows_its_regions_and_frames(client):
    text = await hover(client, "Cup, Bottle")
    assert "**object type Cup**" in text and "cup.yaml" in text
    assert "`opening`: Cylinder(" in text and "`handle`: Cup * Pose(xyz = [52 mm, 0 mm, 55 mm])" in text


async def test_a_sub_strategy_call_shows_its_signature_and_post_condition(client):
    text = await hover(client, ": BringOver", offset=3)
    assert "strategy BringOver(bottle: Bottle, cup: Cup)" in text
    assert "target `above`" in text and "post: ◻ bottle.opening.r ∈ cup.opening" in text


async def test_a_node_shows_its_kind_constraints_and_arcs(client):
    text = await hover(client, "above -> tilted")
    assert "node `above`** of PourIn" in text and "arcs: s -> above, above -> tilted" in text


async def test_nothing_to_say_between_names(client):
    assert await hover(client, "    start s", offset=1) is None
