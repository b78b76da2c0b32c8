"""trigrasp.load_object and trigrasp.load_hand: geometry as numpy arrays."""

import json
import math
import os

import numpy as np
import pytest

import trigrasp
from conftest import SOURCE_DIR, cli_json


def test_box_primitive_geometry():
    sx, sy, sz = 0.06, 0.04, 0.2
    box = trigrasp.load_object("box:%g,%g,%g" % (sx, sy, sz))
    assert box.source == "box:0.06,0.04,0.2"
    assert box.vertices.shape[1] == 3 and box.vertices.dtype == np.float64
    assert box.triangles.shape[1] == 3
    assert box.triangles.min() >= 0 and box.triangles.max() < len(box.vertices)
    # Analytic values of a centred box (contract §1): centre 0, rho = half the diagonal.
    np.testing.assert_allclose(box.bounds, [[-sx / 2, -sy / 2, -sz / 2], [sx / 2, sy / 2, sz / 2]],
                               atol=1e-15)
    np.testing.assert_allclose(box.center, [0, 0, 0], atol=1e-15)
    assert box.torque_scale == pytest.approx(0.5 * math.sqrt(sx * sx + sy * sy + sz * sz),
                                             rel=1e-12)
    assert box.volume == pytest.approx(sx * sy * sz, rel=1e-9)
    # A ray from x = 1 towards -x meets the face x = sx/2 with outward normal +x.
    hit = box.cast_ray([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0])
    assert hit["t"] == pytest.approx(1.0 - sx / 2, abs=1e-12)
    np.testing.assert_allclose(hit["point"], [sx / 2, 0, 0], atol=1e-12)
    np.testing.assert_allclose(hit["normal"], [1, 0, 0], atol=1e-12)
    assert box.cast_ray([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]) is None
    # The centre is sy/2 from the nearest face; a point 1 cm outside a face is +0.01.
    d = box.signed_distance(np.array([[0.0, 0.0, 0.0], [sx / 2 + 0.01, 0.0, 0.0]]))
    np.testing.assert_allclose(d, [-sy / 2, 0.01], atol=1e-12)


def test_bundled_scan_matches_its_file(source_dir):
    path = os.path.join(source_dir, "meshes", "data", "ycb", "005_tomato_soup_can.obj")
    obj = trigrasp.load_object(path)
    # Counted independently from the OBJ text: 'v' and 'f' lines (triangles, no welding).
    lines = open(path).read().splitlines()
    assert len(obj.vertices) == sum(1 for l in lines if l.startswith("v "))
    assert len(obj.triangles) <= sum(1 for l in lines if l.startswith("f "))
    info = json.loads(cli_json("info", path))
    np.testing.assert_allclose(obj.center, info["center"], rtol=0, atol=1e-15)
    assert obj.torque_scale == info["torque_scale"]


def test_bad_object_raises_value_error():
    with pytest.raises(ValueError, match="box"):
        trigrasp.load_object("box:0.06,abc")
    with pytest.raises(ValueError, match="no_such_file"):
        trigrasp.load_object("/nonexistent/no_such_file.obj")


def test_hand_fk_matches_the_cli():
    hand = trigrasp.load_hand("barrett8")
    assert hand.num_dofs == 8
    assert len(hand.joint_names) == hand.num_joints
    assert hand.q_lower.shape == (hand.num_dofs,)
    joints = {"bh_j11_joint": 0.4, "bh_j12_joint": 1.1, "bh_j33_joint": 0.3}
    poses = hand.fk(joints)
    cli = json.loads(cli_json("fk", "--hand", "barrett8", "--joints", json.dumps(joints)))
    for name, pose in cli["links"].items():
        X = poses[name]
        # The CLI prints 17 significant digits: equal to ~1e-16 m.
        np.testing.assert_allclose(X[:3, 3], pose["position"], atol=1e-15)
        w, x, y, z = pose["quaternion"]
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        np.testing.assert_allclose(X[:3, :3], R, atol=1e-12)
    assert set(poses) == set(hand.link_names)


def test_hand_fk_in_a_wrist_frame_and_couplings():
    hand = trigrasp.load_hand("bh282")
    q = 0.5 * (hand.q_lower + hand.q_upper)
    W = np.eye(4)
    c, s = math.cos(0.7), math.sin(0.7)
    W[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    W[:3, 3] = [0.1, -0.2, 0.3]
    local, placed = hand.fk(q), hand.fk(q, wrist_pose=W)
    for name in local:
        # X_OL = X_OH X_HL: products of rotations, 1e-15-level rounding.
        np.testing.assert_allclose(placed[name], W @ local[name], atol=1e-14)
    np.testing.assert_allclose(local[hand.root_link], np.eye(4), atol=0)
    values = hand.joint_values(q)
    # BH-282 URDF mimic: bh_j13 follows bh_j12 with multiplier 0.3442622950819672.
    assert values["bh_j13_joint"] == pytest.approx(0.3442622950819672 * values["bh_j12_joint"],
                                                   rel=1e-15)
    with pytest.raises(ValueError, match="q"):
        hand.fk(np.zeros(hand.num_dofs + 1))
    with pytest.raises(ValueError, match="no_such"):
        hand.fk({"no_such_joint": 0.1})


def test_sdh_and_kg3_load_and_match_the_cli():
    assert {"sdh", "kg3"} <= set(trigrasp.bundled_hands())
    for name, dofs, thumb in (("sdh", 7, "F3"), ("kg3", 3, "F3")):
        hand = trigrasp.load_hand(name)
        assert hand.num_dofs == dofs
        assert hand.finger_names == ["F1", "F2", "F3"]
        assert hand.thumb == thumb
        assert hand.warnings == []
        q = 0.5 * (hand.q_lower + hand.q_upper)
        values = hand.joint_values(q)
        poses = hand.fk(q)
        cli = json.loads(cli_json("fk", "--hand", name, "--joints", json.dumps(values)))
        assert set(cli["pads"]) == set(hand.pad_names)
        for link, pose in cli["links"].items():
            np.testing.assert_allclose(poses[link][:3, 3], pose["position"], atol=1e-15)
    # The KG-3's tip joints are held at 0 whatever its finger joints do.
    kg3 = trigrasp.load_hand("kg3")
    values = kg3.joint_values(kg3.q_upper)
    assert [values["j2n6s300_joint_finger_tip_%d" % k] for k in (1, 2, 3)] == [0.0, 0.0, 0.0]


def test_a_hand_whose_zero_pose_is_outside_its_limits_says_so():
    path = os.path.join(SOURCE_DIR, "tests", "kinematics", "data", "scissor3.json")
    hand = trigrasp.load_hand(path)
    assert hand.thumb == "A"
    assert len(hand.warnings) == 1 and "C_j1" in hand.warnings[0]
