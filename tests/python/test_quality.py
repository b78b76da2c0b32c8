"""trigrasp.quality: numpy in, the `trigrasp quality` JSON out (contract §3, §5)."""

import json
import math

import numpy as np
import pytest

import trigrasp
from conftest import cli_json


def three_fingers_on_sphere(r=0.03):
    # Three contacts at 0, 100 and 240 degrees on a sphere (slightly off the equator), normals
    # towards its centre. Not symmetric, so the wrench centroid P is away from O (finite J).
    angles = np.radians([0.0, 100.0, 240.0])
    lat = np.radians([0.0, 10.0, -5.0])
    points = r * np.stack([np.cos(lat) * np.cos(angles), np.cos(lat) * np.sin(angles),
                           np.sin(lat)], axis=1)
    normals = -points / r
    return points, normals


def request_json(points, normals, **settings):
    d = {"contacts": [{"point": p.tolist(), "normal": n.tolist()} for p, n in zip(points, normals)]}
    d.update(settings)
    return json.dumps(d)


@pytest.mark.parametrize("settings", [
    {},
    {"friction": 0.3, "cone_edges": 6},
    {"contact_model": "soft_finger", "torsional_friction": 0.01, "center": [0.001, 0.0, 0.0],
     "torque_scale": 0.05},
    {"contact_model": "frictionless"},
])
def test_same_bytes_as_the_cli(settings):
    points, normals = three_fingers_on_sphere()
    cli = cli_json("quality", "-", stdin=request_json(points, normals, **settings))
    q = trigrasp.quality(points, normals, **settings)
    # The CLI prints the same document plus a newline.
    assert q.to_json() + "\n" == cli
    assert q.to_dict() == json.loads(cli)


def test_attributes_match_the_dict():
    points, normals = three_fingers_on_sphere()
    q = trigrasp.quality(points, normals, friction=0.5)
    d = q.to_dict()
    assert q.force_closure == d["force_closure"]
    for key in ("J_normalized", "epsilon", "volume", "s", "d"):
        assert getattr(q, key) == d[key]
    # Contract §3: J = (s - d) / d and J_normalized = (s - d) / max(s, d).
    assert q.J == pytest.approx((q.s - q.d) / q.d, rel=1e-12)
    assert q.J_normalized == pytest.approx((q.s - q.d) / max(q.s, q.d), rel=1e-12)
    assert q.force_closure == (q.s > q.d)


def test_frictionless_pair_is_not_force_closure():
    # Two antipodal frictionless contacts give 2 wrench points: rank < 6, so s = 0 and
    # J = (0 - d) / d = -1 exactly (contract §3).
    points = np.array([[0.02, 0.0, 0.0], [-0.02, 0.0, 0.0]])
    normals = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    q = trigrasp.quality(points, normals, contact_model="frictionless")
    assert not q.force_closure
    assert q.s == 0.0
    assert q.J == -1.0
    assert q.epsilon == 0.0


def test_accepts_lists_and_float32():
    points, normals = three_fingers_on_sphere()
    a = trigrasp.quality(points, normals)
    b = trigrasp.quality(points.tolist(), normals.tolist())
    assert a.to_json() == b.to_json()
    c = trigrasp.quality(points.astype(np.float32), normals.astype(np.float32))
    # float32 rounding moves the contacts by ~1e-9 m: J changes in the 7th digit at most.
    assert c.J == pytest.approx(a.J, rel=1e-5)


def test_bad_input_raises_value_error_naming_the_field():
    points, normals = three_fingers_on_sphere()
    with pytest.raises(ValueError, match=r"contacts\[0\]\.normal"):
        trigrasp.quality(points, normals * np.array([[0.5], [1.0], [1.0]]))
    with pytest.raises(ValueError, match="normals"):
        trigrasp.quality(points, normals[:2])
    with pytest.raises(ValueError, match="contact_model"):
        trigrasp.quality(points, normals, contact_model="sticky")
    with pytest.raises(ValueError, match="friction"):
        trigrasp.quality(points, normals, friction=-1.0)
