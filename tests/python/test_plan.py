"""trigrasp.plan: the `trigrasp plan` options and JSON, numpy views of the grasp."""

import json
import os

import numpy as np
import pytest

import trigrasp
from conftest import run_cli, without_timing

# A deterministic budget (evaluations, not wall time): the same answer on any machine load.
RANDOM = dict(planner="random", seed=3, max_evaluations=400)


@pytest.fixture(scope="module")
def box_plan():
    return trigrasp.plan("box:0.05,0.05,0.12", **RANDOM)


def test_random_plan_equals_the_cli(box_plan, tmp_path):
    out = tmp_path / "plan.json"
    code, stdout, err = run_cli("plan", "box:0.05,0.05,0.12", "--planner", "random", "--seed", "3",
                                "--max-evaluations", "400", "--out", str(out))
    assert code in (0, 1), err
    cli = json.loads(out.read_text())
    assert code == (0 if box_plan.success else 1)
    # Everything but the wall time is the same document.
    assert without_timing(box_plan.to_dict()) == without_timing(cli)
    assert json.loads(box_plan.to_json()) == box_plan.to_dict()


def test_grasp_arrays_agree_with_the_dict_and_quality(box_plan):
    if not box_plan.success:
        pytest.fail("the random planner found no grasp of a 5 cm box: " + box_plan.message)
    g = box_plan.grasp
    d = box_plan.to_dict()["grasp"]
    np.testing.assert_array_equal(g.contact_points, [c["point"] for c in d["contacts"]])
    np.testing.assert_array_equal(g.contact_normals, [c["normal"] for c in d["contacts"]])
    assert g.fingers == [c["finger"] for c in d["contacts"]]
    assert g.type == d["type"]
    np.testing.assert_allclose(np.linalg.norm(g.contact_normals, axis=1), 1.0, atol=1e-12)
    # Contract §7: grasp.quality equals `quality` on grasp.contacts with the plan's settings,
    # center and torque_scale.
    obj = box_plan.object
    q = trigrasp.quality(g.contact_points, g.contact_normals, friction=0.5, cone_edges=8,
                         center=obj.center, torque_scale=obj.torque_scale)
    assert q.to_dict() == g.quality.to_dict()
    assert g.quality.force_closure and g.quality.J > 0
    # The wrist pose and joints put the hand where FK says: the root link at the wrist pose.
    poses = box_plan.hand.fk(g.joints, wrist_pose=g.wrist_pose)
    np.testing.assert_allclose(poses[box_plan.hand.root_link], g.wrist_pose, atol=1e-15)
    R = g.wrist_pose[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert g.q.shape == (box_plan.hand.num_dofs,)


def test_page_of_a_plan(box_plan, tmp_path):
    path = tmp_path / "grasp.html"
    box_plan.write_page(str(path))
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>") and "trigrasp-scene" in text
    path2 = tmp_path / "grasp2.html"
    trigrasp.write_page(box_plan.to_dict(), str(path2))
    assert path2.read_text(encoding="utf-8") == text


def test_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="planner"):
        trigrasp.plan("box:0.05,0.05,0.12", planner="magic")
    with pytest.raises(ValueError, match="grasp_type"):
        trigrasp.plan("box:0.05,0.05,0.12", grasp_type="spherical")  # Table 2: not for boxes
    with pytest.raises(ValueError, match="friction"):
        trigrasp.plan("box:0.05,0.05,0.12", friction=-0.1)


def test_optimize_plan_equals_the_cli(tmp_path):
    # The default planner with an evaluation budget (deterministic per seed).
    args = ["box:0.05,0.05,0.12", "--seed", "2", "--max-evaluations", "300"]
    out = tmp_path / "plan.json"
    code, _, err = run_cli("plan", *args, "--out", str(out))
    assert code in (0, 1), err
    p = trigrasp.plan("box:0.05,0.05,0.12", seed=2, max_evaluations=300)
    assert p.to_dict()["planner"] == "optimize"
    assert without_timing(p.to_dict()) == without_timing(json.loads(out.read_text()))
