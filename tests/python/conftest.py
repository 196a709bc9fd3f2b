"""Fixtures shared by the Python tests."""
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def table_mixed_pcd(tmp_path_factory):
    """The README sample scene rendered once by edgegrasp_synth (a path to the .pcd)."""
    pcd = str(tmp_path_factory.mktemp("scene") / "table_mixed.pcd")
    subprocess.run([os.path.join(os.environ["EDGEGRASP_BIN"], "edgegrasp_synth"),
                    os.path.join(os.environ["EDGEGRASP_SOURCE_DIR"],
                                 "samples/scenes/table_mixed.yaml"), "-o", pcd],
                   check=True, capture_output=True)
    return pcd
