"""Shared fixtures for the authored robots: pinocchio models and collision geometry."""

from __future__ import annotations

import pinocchio as pin
import pytest
import yaml
from robots_helpers import KUKA_DIR, KUKA_URDF


@pytest.fixture(scope="session")
def kuka_model() -> pin.Model:
    """The kuka-schunk model with coupled (mimic) distal finger joints."""
    return pin.buildModelFromUrdf(str(KUKA_URDF), mimic=True)


@pytest.fixture(scope="session")
def kuka_yaml() -> dict:
    return yaml.safe_load((KUKA_DIR / "robot.yaml").read_text())
