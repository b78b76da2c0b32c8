"""Runs every script in python/examples/ (the README's Python example among them)."""

import glob
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = sorted(glob.glob(os.path.join(SOURCE_DIR, "python", "examples", "*.py")))


def test_there_are_examples():
    assert EXAMPLES


@pytest.mark.parametrize("path", EXAMPLES, ids=os.path.basename)
def test_example_runs(path, tmp_path):
    r = subprocess.run([sys.executable, path], cwd=tmp_path, capture_output=True, text=True,
                       timeout=300, env=dict(os.environ))
    assert r.returncode == 0, r.stdout + r.stderr
