"""h5py reads a dataset file written by the C++ writer as documented in dataset/grasp_file.h:
every field of every grasp equals the same grasp in the contract JSON that the plan command's
writer produced (exactly: both hold the same doubles), booleans come back as numpy bool, J's
+inf as inf (JSON null), strings as UTF-8."""

import json
import math
import os
import subprocess

import h5py
import numpy as np
import pytest

WRITER = os.environ.get("DATASET_SAMPLE_WRITER")


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    assert WRITER, "DATASET_SAMPLE_WRITER (the write_sample_file binary) is not set"
    d = tmp_path_factory.mktemp("h5py")
    h5, js = str(d / "sample.h5"), str(d / "sample.json")
    r = subprocess.run([WRITER, h5, js], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    with open(js) as f:
        doc = json.load(f)
    return h5, doc


def rows(f, group, i):
    off = f[group + "/offset"][:]
    return slice(int(off[i]), int(off[i + 1]))


def test_root_object_and_metadata(sample):
    path, doc = sample
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] == "trigrasp.grasps"
        assert f.attrs["format_version"] == 1
        assert f.attrs["hand"] == "bh282"
        assert f.attrs["seed"] == 1 and f.attrs["seed"].dtype == np.uint64
        assert f.attrs["num_grasps"] == len(doc["grasps"])
        assert list(f["object"].attrs["center"]) == doc["center"]
        assert f["object"].attrs["torque_scale"] == doc["torque_scale"]
        assert f["settings"].attrs["friction"] == 0.5
        assert f["settings"].attrs["cone_edges"] == 8
        assert f["settings"].attrs["validate"] is np.True_ or f["settings"].attrs["validate"] == True
        assert f["versions"].attrs["trigrasp"]
        assert f["versions"].attrs["hdf5"] == "%d.%d.%d" % h5py.h5.get_libversion()
        assert list(f["joint_names"].asstr()[:]) == doc["joint_names"]


def test_every_grasp_equals_the_contract_json(sample):
    path, doc = sample
    with h5py.File(path, "r") as f:
        g = f["grasps"]
        n = len(doc["grasps"])
        assert g["type"].shape == (n,)
        assert g["position"].shape == (n, 3) and g["quaternion"].shape == (n, 4)
        assert g["joints"].shape == (n, len(doc["joint_names"]))
        assert g["quality/force_closure"].dtype == np.bool_
        names = list(f["joint_names"].asstr()[:])
        types = g["type"].asstr()[:]
        fingers = g["contacts/finger"].asstr()[:]
        links = g["contacts/link"].asstr()[:]
        pnames = g["preform/name"].asstr()[:]
        for i, want in enumerate(doc["grasps"]):
            assert types[i] == want["type"]
            assert list(g["position"][i]) == want["wrist_pose"]["position"]
            assert list(g["quaternion"][i]) == want["wrist_pose"]["quaternion"]
            assert dict(zip(names, g["joints"][i].tolist())) == want["joints"]
            c = rows(f, "grasps/contacts", i)
            got = [{"finger": fi, "link": li, "point": p.tolist(), "normal": nn.tolist()}
                   for fi, li, p, nn in zip(fingers[c], links[c], g["contacts/point"][c],
                                            g["contacts/normal"][c])]
            assert got == want["contacts"]
            p = rows(f, "grasps/preform", i)
            assert dict(zip(pnames[p], g["preform/value"][p].tolist())) == want["preform"]
            q = want["quality"]
            assert bool(g["quality/force_closure"][i]) == q["force_closure"]
            J = g["quality/J"][i]
            assert (math.isinf(J) and J > 0) if q["J"] is None else J == q["J"]
            for k in ("J_normalized", "epsilon", "volume"):
                assert g["quality/" + k][i] == q[k]
            assert g["max_penetration_m"][i] == want["max_penetration_m"]
            assert g["max_reach_error_m"][i] == want["max_reach_error_m"]


def test_physics_verdicts(sample):
    path, doc = sample
    with h5py.File(path, "r") as f:
        ph = f["grasps/physics"]
        assert ph["held"].dtype == np.bool_
        phases = ph["failed_phase"].asstr()[:]
        for i, v in enumerate(doc["physics"]):
            assert bool(ph["held"][i]) == v["held"]
            assert phases[i] == ("" if v["held"] else v["failed_phase"])
            assert ph["max_push_held_g"][i] == (1.0 if v["held"] else 0.0)


def test_contact_offsets_cover_every_row(sample):
    path, doc = sample
    with h5py.File(path, "r") as f:
        off = f["grasps/contacts/offset"][:]
        assert off.dtype == np.int64 and off[0] == 0
        assert off[-1] == f["grasps/contacts/point"].shape[0]
        assert list(np.diff(off)) == [len(g["contacts"]) for g in doc["grasps"]]
        # The palm-supported pinch has its fourth, palm contact.
        types = list(f["grasps/type"].asstr()[:])
        if "palm_supported_pinch" in types:
            i = types.index("palm_supported_pinch")
            assert "palm" in list(f["grasps/contacts/finger"].asstr()[rows(f, "grasps/contacts", i)])
