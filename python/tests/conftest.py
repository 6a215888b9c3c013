# Where the tests find the built command line and the project's files (set by CTest; defaults
# for a run from the source tree after ./scripts/build).
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("C2C_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CLI = pathlib.Path(os.environ.get("C2C_CLI", SOURCE_DIR / "build/release/apps/cloud2cad/cloud2cad"))


@pytest.fixture
def cli():
    return str(CLI)


@pytest.fixture
def example():
    return SOURCE_DIR / "examples" / "block_through_hole_3view.ply"


@pytest.fixture
def kinect():
    return SOURCE_DIR / "examples" / "boxes_kinect.ply"
