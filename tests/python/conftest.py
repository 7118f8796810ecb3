"""Shared fixtures of the Python module's tests. ctest (tests/CMakeLists.txt)
sets PYTHONPATH to the build tree's python/ and OOZE_CLI to the ooze binary."""

import json
import os
import subprocess

import pytest

import ooze


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("OOZE_CLI")
    if not path:
        pytest.fail("OOZE_CLI must name the ooze binary (ctest sets it)")
    return path


def cli_report(cli, tmp_path, *args):
    """Runs `ooze run` quietly with a report and returns the report."""
    report = tmp_path / "report.json"
    subprocess.run([cli, "run", *args, "--quiet", "--report", str(report)], check=True)
    return json.loads(report.read_text())


@pytest.fixture
def dam_break():
    world = ooze.World(ooze.load_scene("dam_break"), threads=2)
    yield world
    world.close()
