"""Grasp sets and datasets from Python: plan(num_grasps=K) equals `trigrasp plan --num-grasps K`
(the "grasps" array, best first, "grasp" = grasps[0]); load_dataset reads a `trigrasp batch`
folder into numpy arrays equal to the same files read with h5py."""

import csv
import json
import math
import os

import h5py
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


@pytest.fixture(scope="module")
def batch_folder(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("batch") / "data")
    code, stdout, err = run_cli("batch", "box:0.06,0.05,0.12", "sphere:0.04", "bad:spec",
                                "--planner", "random", "--num-grasps", "4", "--seed", "2",
                                "--hands", "barrett8,bh282", "--out", out)
    assert code == 0, err
    summary = json.loads(stdout)
    assert summary["objects"] == 3 and summary["failures"] == 2  # bad:spec with both hands
    return out


def test_load_dataset_equals_h5py(batch_folder):
    sets = trigrasp.load_dataset(batch_folder)
    with open(os.path.join(batch_folder, "index.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["file"]]
    assert [os.path.basename(s["path"]) for s in sets] == [r["file"] for r in rows]
    assert [s["hand"] for s in sets] == ["barrett8", "bh282", "barrett8", "bh282"]
    for s, r in zip(sets, rows):
        assert len(s["type"]) == int(r["num_grasps"])
        with h5py.File(s["path"], "r") as f:
            g = f["grasps"]
            assert list(g["type"].asstr()[:]) == s["type"]
            assert list(f["joint_names"].asstr()[:]) == s["joint_names"]
            for key, path in [("position", "position"), ("quaternion", "quaternion"),
                              ("joints", "joints"), ("J", "quality/J"),
                              ("J_normalized", "quality/J_normalized"),
                              ("epsilon", "quality/epsilon"), ("volume", "quality/volume"),
                              ("force_closure", "quality/force_closure"),
                              ("max_penetration_m", "max_penetration_m"),
                              ("contact_offset", "contacts/offset"),
                              ("contact_point", "contacts/point"),
                              ("contact_normal", "contacts/normal"),
                              ("preform_offset", "preform/offset"),
                              ("preform_value", "preform/value")]:
                np.testing.assert_array_equal(s[key], g[path][()], err_msg=key)
                assert s[key].dtype == g[path].dtype, key
            assert s["contact_finger"] == list(g["contacts/finger"].asstr()[:])
            assert s["settings"]["num_grasps"] == 4 and s["seed"] == 2
        # The arrays have the documented shapes.
        n, k = len(s["type"]), len(s["joint_names"])
        assert s["joints"].shape == (n, k) and s["quaternion"].shape == (n, 4)
        assert s["contact_offset"][-1] == s["contact_point"].shape[0]
    one = trigrasp.load_dataset(sets[0]["path"])
    np.testing.assert_array_equal(one["position"], sets[0]["position"])
    with pytest.raises(ValueError, match="not an HDF5 file"):
        trigrasp.load_dataset(os.path.join(batch_folder, "index.csv"))
