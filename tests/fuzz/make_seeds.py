#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus/<target>/ (run once; the output is committed).

Small, valid and near-valid inputs for each target, so libFuzzer starts from the formats'
interesting paths instead of from nothing. Files found by fuzzing are added next to them by
`scripts/fuzz --merge`.
"""
import json
import math
import os
import re
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def put(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(d, name), mode) as f:
        f.write(data)


# A 5 cm cube (metres, passes the loader's unit check) and a tetrahedron.
CUBE_V = [(x, y, z) for x in (0, .05) for y in (0, .05) for z in (0, .05)]
CUBE_F = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
TET_V = [(0, 0, 0), (.04, 0, 0), (0, .04, 0), (0, 0, .04)]
TET_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def tris(faces):
    for f in faces:
        for k in range(1, len(f) - 1):
            yield (f[0], f[k], f[k + 1])


def obj(v, f, extra=""):
    s = "# seed\n" + "".join("v %g %g %g\n" % p for p in v) + extra
    return s + "".join("f " + " ".join(str(i + 1) for i in face) + "\n" for face in f)


put("mesh_obj", "cube_quads.obj", obj(CUBE_V, CUBE_F))
put("mesh_obj", "tetra.obj", obj(TET_V, TET_F))
put("mesh_obj", "tetra_vt_vn.obj",
    "o tetra\n" + "".join("v %g %g %g\n" % p for p in TET_V) + "vt 0 0\nvt 1 0\nvt 0 1\n"
    "vn 0 0 -1\nvn 0 -1 0\nvn -1 0 0\nvn 1 1 1\n"
    "f 1/1/1 3/3/1 2/2/1\nf 1//2 2//2 4//2\nf 1/1 4/2 3/3\nf -3/1/4 -2/2/4 -1/3/4\n")
put("mesh_obj", "flat_triangle.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n")
put("mesh_obj", "groups_degenerate.obj",
    "g a\nusemtl m\ns 1\n" + "".join("v %g %g %g\n" % p for p in TET_V) +
    "o convex_0\nf 1 2 2\nf 1 2 3 4\nl 1 2\np 3\n")

# STL: ASCII cube, binary tetra, binary whose header starts with "solid".
def stl_ascii(v, f):
    s = "solid seed\n"
    for a, b, c in tris(f):
        s += "facet normal 0 0 0\n outer loop\n"
        for i in (a, b, c):
            s += "  vertex %g %g %g\n" % v[i]
        s += " endloop\nendfacet\n"
    return s + "endsolid seed\n"


def stl_binary(v, f, header=b"binary seed"):
    t = list(tris(f))
    out = header.ljust(80, b"\0") + struct.pack("<I", len(t))
    for a, b, c in t:
        out += struct.pack("<12fH", 0, 0, 0, *v[a], *v[b], *v[c], 0)
    return out


put("mesh_stl", "cube_ascii.stl", stl_ascii(CUBE_V, CUBE_F))
put("mesh_stl", "tetra_binary.stl", stl_binary(TET_V, TET_F))
put("mesh_stl", "tetra_binary_solid_header.stl", stl_binary(TET_V, TET_F, b"solid but binary"))
put("mesh_stl", "flat_triangle_binary.stl", stl_binary([(0, 0, 0), (.1, 0, 0), (0, .1, 0)], [(0, 1, 2)]))

# PLY: ASCII cube with quads, binary tetra, a point cloud (vertices, no faces).
def ply_ascii(v, f):
    s = ("ply\nformat ascii 1.0\ncomment seed\nelement vertex %d\nproperty float x\n"
         "property float y\nproperty float z\nelement face %d\n"
         "property list uchar int vertex_indices\nend_header\n") % (len(v), len(f))
    s += "".join("%g %g %g\n" % p for p in v)
    return s + "".join("%d %s\n" % (len(face), " ".join(map(str, face))) for face in f)


def ply_binary(v, f):
    h = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\n"
         "property double y\nproperty double z\nelement face %d\n"
         "property list uchar uint vertex_indices\nend_header\n") % (len(v), len(f))
    out = h.encode()
    for p in v:
        out += struct.pack("<3d", *p)
    for face in f:
        out += struct.pack("<B%dI" % len(face), len(face), *face)
    return out


put("mesh_ply", "cube_ascii.ply", ply_ascii(CUBE_V, CUBE_F))
put("mesh_ply", "tetra_binary.ply", ply_binary(TET_V, TET_F))
put("mesh_ply", "point_cloud.ply",
    ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
     "property float z\nend_header\n") + "".join("%g %g %g\n" % p for p in TET_V))
put("mesh_ply", "colors_normals.ply",
    ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
     "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
     "property uchar red\nproperty uchar green\nproperty uchar blue\n"
     "element face 4\nproperty list uchar int vertex_indices\nend_header\n") +
    "".join("%g %g %g 0 0 1 255 0 0\n" % p for p in TET_V) +
    "".join("3 %d %d %d\n" % f for f in TET_F))

# Primitive specs (contract §4) and near misses.
for i, s in enumerate(["box:0.06,0.04,0.2", "sphere:0.035", "cylinder:0.03,0.12",
                       "cone:0.04,0.01,0.15", "cone:0.04,0,0.15", "box: 0.06 , 0.04,0.2",
                       "sphere:1e-3", "cylinder:0.03,", "box:0.06,abc,0.2", "cone:0,0,1",
                       "sphere:-1", "box:1e308,1e308,1e308", "sphere:inf", "cylinder:nan,1"]):
    put("primitive_spec", "spec_%02d.txt" % i, s)

# Fitting (fit_fuzzer.cc reads the bytes as parameters): one seed per mesh kind (frustum, cup,
# cup stack, thin shell, revolution profile, noisy primitive) with mid-range parameters, and a
# frustum tapering by 10 % (below FitOptions::min_cone_taper).
KINDS = ["frustum", "cup", "cup_stack", "thin_shell", "revolution", "noisy_primitive"]
for kind, name in enumerate(KINDS):
    put("fit", "%d_%s.bin" % (kind, name), bytes([kind, 24]) + bytes([0x80] * 64))
put("fit", "0_frustum_taper_10_percent.bin", bytes([0, 32, 0x80, 0, 0x80, 0, 0, 0x40, 0]) +
    bytes([0x80] * 40))

# Quality requests (contract §5).
def contacts(n, r=0.05):
    out = []
    for k in range(n):
        a = 2 * math.pi * k / n
        p = [r * math.cos(a), r * math.sin(a), 0.01 * k]
        out.append({"point": p, "normal": [-math.cos(a), -math.sin(a), 0]})
    return out


quality_seeds = {
    "three_fingers": {"contacts": contacts(3)},
    "four_soft": {"contacts": contacts(4), "contact_model": "soft_finger",
                  "torsional_friction": 0.01, "friction": 0.8, "cone_edges": 6},
    "two_frictionless": {"contacts": contacts(2), "contact_model": "frictionless"},
    "center_scale": {"contacts": contacts(3), "center": [0, 0, 0.01], "torque_scale": 0.07,
                     "cone_edges": 4.0},
    "plan_contacts": {"contacts": [dict(c, finger="F%d" % (i + 1), link="l") for i, c in
                                   enumerate(contacts(3))], "friction": 0.5},
    "bad_normal": {"contacts": [{"point": [0, 0, 0], "normal": [0, 0, 2]}]},
}
for name, q in quality_seeds.items():
    put("quality_json", name + ".json", json.dumps(q))
put("quality_json", "malformed.json", '{"contacts": [{"point": [1,2,3], "normal": [0,0,')

# Hands: a description + URDF with box/cylinder collision geometry (cheap to load), and the real
# BH8-282 description + URDF (meshes/*.stl resolve to the bundled meshes in the fuzzer's folder).
SEP = "\n@@URDF@@\n"
hands = os.path.join(ROOT, "kinematics", "hands")
urdf = open(os.path.join(hands, "barrett_hand", "bh282.urdf")).read()
urdf = re.sub(r"<!--.*?-->", "", urdf, flags=re.S)
urdf = re.sub(r"\s*<inertial>.*?</inertial>", "", urdf, flags=re.S)
urdf = re.sub(r"\s*<visual>.*?</visual>", "", urdf, flags=re.S)
urdf = re.sub(r"\s*<material name=\"\w+\">\s*<color[^>]*>\s*</material>", "", urdf, flags=re.S)
urdf = re.sub(r"\s*<contact_coefficients[^>]*>", "", urdf)
urdf = re.sub(r"\n\s*\n", "\n", urdf)
sizes = {"palm": '<box size="0.08 0.08 0.05" />', "knuckle": '<cylinder radius="0.012" length="0.03" />',
         "finger_tip": '<box size="0.05 0.015 0.012" />', "finger": '<box size="0.07 0.015 0.012" />'}
def prim(m):
    f = m.group(1)
    for key in ("palm", "knuckle", "finger_tip", "finger"):
        if key in f:
            return sizes[key]
    return '<sphere radius="0.01" />'
urdf_prim = re.sub(r'<mesh filename="meshes/(\w+)\.stl" />', prim, urdf)


def older_form(name):
    """A bundled Barrett description in the older form (proximal_joint/distal_joint, F3 the
    thumb, no closing signs or preshapes), which must keep loading."""
    desc = json.load(open(os.path.join(hands, name + ".json")))
    for key in ("thumb", "preshapes"):
        desc.pop(key, None)
    for fng in desc["fingers"]:
        flex = fng.pop("flex_joints")
        fng.pop("closing", None)
        fng["proximal_joint"], fng["distal_joint"] = flex
    return desc


for name in ("bh282", "barrett8"):
    desc = older_form(name)
    desc.pop("comment", None)
    desc["urdf"] = "hand.urdf"
    text = json.dumps(desc, indent=1)
    put("hand", name + "_primitives.txt", text + SEP + urdf_prim)
desc = older_form("bh282")
desc.pop("comment", None)
desc["urdf"] = "hand.urdf"
put("hand", "bh282_meshes.txt", json.dumps(desc, indent=1) + SEP + urdf)
explicit = older_form("bh282")
explicit.pop("comment", None)
explicit["urdf"] = "hand.urdf"
explicit["sample_spacing"] = 0.01
for fng in explicit["fingers"]:
    fng["tip_pad"] = {"link": fng["tip_pad"]["link"], "point": [0.03, 0, 0], "normal": [0, 1, 0]}
    fng["inner_pad"]["region"] = {"center": [0, 0, 0], "radius": 0.02}
put("hand", "bh282_explicit_pads.txt", json.dumps(explicit, indent=1) + SEP + urdf_prim)
# Today's form on a box hand with three flex joints per finger and scissor spread joints
# (tests/kinematics/data/scissor3): everything derived, then the same with rules, a held joint,
# explicit closing signs and the thumb named.
fixture = os.path.join(ROOT, "tests", "kinematics", "data")
scissor_urdf = re.sub(r"<!--.*?-->", "", open(os.path.join(fixture, "scissor3.urdf")).read(), flags=re.S)
scissor = json.load(open(os.path.join(fixture, "scissor3.json")))
scissor.pop("comment", None)
scissor["urdf"] = "hand.urdf"
put("hand", "scissor3_derived.txt", json.dumps(scissor, indent=1) + SEP + scissor_urdf)
scissor["thumb"] = "A"
scissor["couplings"] = [{"joint": "A_j3", "follows": "A_j2", "multiplier": 0, "offset": 0.1}]
scissor["fingers"][0]["closing"] = [1, 1, 1]
scissor["fingers"][2]["flex_joints"] = ["C_j1", "C_j2", "C_j3"]
scissor["preshapes"] = {"default": {"flex": 0.3},
                        "spherical": {"spread_angle": 0.2, "joints": {"scissor_b": 0.1}},
                        "palm_supported_pinch": {"enabled": False}}
scissor["palm"] = [scissor["palm"], {"name": "palm_edge", "direction": [1, 0, 0]}]
put("hand", "scissor3_rules.txt", json.dumps(scissor, indent=1) + SEP + scissor_urdf)
put("hand", "not_json.txt", "{\"name\": \"x\", \"urdf\": " + SEP + "<robot name='x'/>")
