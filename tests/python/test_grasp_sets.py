"""Grasp sets from Python: plan(num_grasps=K) equals `trigrasp plan --num-grasps K` (the
"grasps" array, best first, "grasp" = grasps[0])."""

import json
import math

import numpy as np
import pytest

import trigrasp
from conftest import run_cli, without_timing

SET = dict(planner="random", seed=2, num_grasps=5)


@pytest.fixture(scope="module")
def cylinder_set():
    return trigrasp.plan("cylinder:0.03,0.12", **SET)


def test_plan_set_equals_the_cli(cylinder_set, tmp_path):
    out = tmp_path / "set.json"
    code, _, err = run_cli("plan", "cylinder:0.03,0.12", "--planner", "random", "--seed", "2",
                           "--num-grasps", "5", "--out", str(out))
    assert code == 0, err
    cli = json.loads(out.read_text())
    assert without_timing(cylinder_set.to_dict()) == without_timing(cli)
    assert len(cli["grasps"]) == 5 and cli["grasp"] == cli["grasps"][0]
    assert cli["settings"]["num_grasps"] == 5
    J = [g["quality"]["J"] for g in cli["grasps"]]
    assert J == sorted(J, reverse=True)


def test_grasp_objects_follow_the_set(cylinder_set):
    d = cylinder_set.to_dict()
    assert [g.to_dict() for g in cylinder_set.grasps] == d["grasps"]
    for g in cylinder_set.grasps:
        # Each grasp of the set scores what `quality` gives its contacts (contract §7).
        q = trigrasp.quality(g.contact_points, g.contact_normals,
                             center=cylinder_set.object.center,
                             torque_scale=cylinder_set.object.torque_scale)
        assert q.to_dict() == g.quality.to_dict()
    # Pairwise diverse: another type, or wrists >= 1 cm or >= 15 deg apart.
    gs = cylinder_set.grasps
    for i in range(len(gs)):
        for j in range(i):
            a, b = gs[i].wrist_pose, gs[j].wrist_pose
            dist = np.linalg.norm(a[:3, 3] - b[:3, 3])
            c = np.clip((np.trace(a[:3, :3].T @ b[:3, :3]) - 1) / 2, -1, 1)
            assert gs[i].type != gs[j].type or dist >= 0.01 or math.acos(c) >= math.radians(15)


def test_without_num_grasps_the_document_has_no_set():
    p = trigrasp.plan("box:0.05,0.05,0.12", planner="random", seed=3, max_evaluations=400)
    assert "grasps" not in p.to_dict()
    assert len(p.grasps) == (1 if p.success else 0)
