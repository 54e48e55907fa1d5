"""Shared fixtures: the repository's scenarios, and the corridor as a scenario dict."""

import json
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "examples" / "scenarios"


@pytest.fixture
def corridor_path():
    return SCENARIOS / "corridor.json"


@pytest.fixture
def corridor_dict(corridor_path):
    return json.loads(corridor_path.read_text())
