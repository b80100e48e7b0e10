"""Fixtures of the regions tests (the catalogue itself is in regions_catalogue.py)."""

from __future__ import annotations

import numpy as np
import pytest
from regions_catalogue import BOUNDED, DIRECTIONS


@pytest.fixture(params=list(BOUNDED), ids=list(BOUNDED))
def region(request):
    return BOUNDED[request.param]


@pytest.fixture(params=list(DIRECTIONS), ids=list(DIRECTIONS))
def direction_cone(request):
    return DIRECTIONS[request.param]


@pytest.fixture
def rng():
    return np.random.default_rng(20240607)
