# pytest fixtures of the Python package's tests (run by ctest: tests/CMakeLists.txt sets
# PYTHONPATH to the build's python/ and GAINTUNE to the CLI binary).
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    """Runs the gaintune binary of the same build; returns the CompletedProcess."""
    binary = os.path.abspath(os.environ["GAINTUNE"])

    def run(*args, check=True):
        p = subprocess.run([binary, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"gaintune {' '.join(args)} exited {p.returncode}: {p.stderr}")
        return p
    return run


@pytest.fixture(scope="session")
def de_plugin():
    return os.environ["GAINTUNE_DE_PLUGIN"]
