"""Writing quantities for people (figures, hovers) and as source text, from one unit table."""

from __future__ import annotations

import math

import pytest

from stratgraph_cli.model.units import Dimension, format_quantity, format_reading, to_si


@pytest.mark.parametrize("value, dimension, text", [
    (0.5, Dimension.TIME, "500 ms"), (1.5, Dimension.TIME, "1.5 s"), (0.0, Dimension.TIME, "0 s"),
    (math.inf, Dimension.TIME, "∞"), (-math.inf, Dimension.TIME, "-∞"),
    (0.25, Dimension.LENGTH, "250 mm"), (2.0, Dimension.LENGTH, "2 m"), (0.0, Dimension.LENGTH, "0 mm"),
    (-0.0, Dimension.LENGTH, "0 mm"), (math.radians(30), Dimension.ANGLE, "30°"), (5.0, Dimension.FORCE, "5 N"),
    (0.1, Dimension.VELOCITY, "0.1 m/s"), (1 / 3, Dimension.NONE, "0.333333"),
])
def test_a_reading_is_rounded_in_the_unit_that_suits_its_size(value, dimension, text):
    assert format_reading(value, dimension) == text


def test_source_text_is_exact_where_a_reading_rounds():
    value = to_si(0.1234567, "mm")
    assert format_reading(value, Dimension.LENGTH) == "0.123457 mm"
    assert format_quantity(value, Dimension.LENGTH) == "0.1234567 mm"
