"""Shared setup of the Python tests: the module comes from the build folder (PYTHONPATH, set by
CTest), the CLI from TRIGRASP_BIN, bundled data from TRIGRASP_SOURCE_DIR."""

import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("TRIGRASP_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BIN = os.environ.get("TRIGRASP_BIN", "trigrasp")


def run_cli(*args, stdin=None):
    """Runs the trigrasp CLI; returns (exit code, stdout, stderr)."""
    r = subprocess.run([BIN, *args], input=stdin, capture_output=True, text=True, timeout=300)
    return r.returncode, r.stdout, r.stderr


def without_timing(d):
    """A plan document without the wall times in stats (the only fields that differ between two
    runs)."""
    d = json.loads(json.dumps(d))
    for wall_time in ("time_ms", "load_ms", "fit_ms", "plan_ms"):
        d["stats"].pop(wall_time)
    return d


def cli_json(*args, stdin=None):
    code, out, err = run_cli(*args, stdin=stdin)
    assert code in (0, 1), err
    return out


@pytest.fixture
def source_dir():
    return SOURCE_DIR
