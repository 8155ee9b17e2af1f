"""Shared fixtures: the osclab program (for cross-checks against the CLI) and the kit PUMA."""
import os

import pytest

import osclab


@pytest.fixture(scope="session")
def osclab_binary():
    path = os.environ.get("OSCLAB_BINARY", "")
    if not path or not os.path.exists(path):
        pytest.fail("OSCLAB_BINARY must name the built osclab program (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def puma():
    return osclab.load_model(osclab.default_model_path())
