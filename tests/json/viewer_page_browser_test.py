"""The grasp viewer page, opened in headless Chromium.

`trigrasp view` writes a page for a plan; Chromium renders it with SwiftShader WebGL. The test
checks that the page reports no error, shows the plan's numbers, and draws the object and the
hand where an independent projection of their geometry says they are: object corners from the
box spec, hand link poses from `trigrasp fk` composed with the wrist pose, link visual meshes
read from the STL files and placed by the URDF visual origins (all in this file, not the page
writer's code). The camera is read back from the page (#viewer-camera).

Environment: TRIGRASP_BIN (the trigrasp executable), TRIGRASP_SOURCE_DIR, optional
TRIGRASP_CHROMIUM (default /usr/bin/chromium).
"""

import json
import math
import os
import re
import struct
import subprocess
import tempfile
import xml.etree.ElementTree as ET
import zlib

import pytest

BIN = os.environ.get("TRIGRASP_BIN", "trigrasp")
SOURCE = os.environ.get("TRIGRASP_SOURCE_DIR",
                        os.path.join(os.path.dirname(__file__), "..", ".."))
CHROMIUM = os.environ.get("TRIGRASP_CHROMIUM", "/usr/bin/chromium")
WIDTH, HEIGHT = 800, 600

BOX = (0.06, 0.06, 0.16)
# Hand approaching the box from -x: hand z -> object +x (rotation of +90 deg about y), palm
# surface (hand z = 0.06 for the BH-282 palm) 1 cm from the box face at x = -0.03.
WRIST = {"position": [-0.10, 0.0, 0.0],
         "quaternion": [math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0]}
JOINTS = {"bh_j11_joint": 0.3, "bh_j21_joint": 0.3, "bh_j12_joint": 0.9, "bh_j22_joint": 0.9,
          "bh_j32_joint": 0.9, "bh_j13_joint": 0.5, "bh_j23_joint": 0.5, "bh_j33_joint": 0.5}
QUALITY = {"force_closure": True, "J": 0.8125, "J_normalized": 0.4483, "epsilon": 0.0731,
           "volume": 0.002}


def plan_json():
    # Contacts on the box faces (points and inward normals of the faces they lie on).
    contacts = [
        {"finger": "F1", "link": "bh_finger_13_link", "point": [0.0, 0.03, 0.02],
         "normal": [0.0, -1.0, 0.0]},
        {"finger": "F2", "link": "bh_finger_23_link", "point": [0.0, 0.03, -0.02],
         "normal": [0.0, -1.0, 0.0]},
        {"finger": "F3", "link": "bh_finger_33_link", "point": [0.0, -0.03, 0.0],
         "normal": [0.0, 1.0, 0.0]},
    ]
    return {
        "status": "success",
        "object": {"source": "box:%g,%g,%g" % BOX, "center": [0, 0, 0],
                   "torque_scale": 0.5 * math.sqrt(sum(s * s for s in BOX)),
                   "primitive": {"primitive": "box", "dimensions": {"size": list(BOX)},
                                 "pose": {"position": [0, 0, 0], "quaternion": [1, 0, 0, 0]},
                                 "fit_score": 1.0}},
        "hand": "barrett8", "planner": "optimize",
        "settings": {"friction": 0.5, "cone_edges": 8, "seed": 1},
        "grasp": {"type": "pinch", "preform": {}, "wrist_pose": WRIST, "joints": JOINTS,
                  "contacts": contacts, "quality": QUALITY,
                  "max_penetration_m": 0.0, "max_reach_error_m": 0.0},
        "stats": {"time_ms": 1.0, "quality_evaluations": 1, "solver_iterations": 1,
                  "seeds_tried": 1},
    }


# ---- small PNG reader (8-bit RGB/RGBA, non-interlaced: what Chromium writes) ----
def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, (depth, ctype, interlace)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    bpp = 4 if ctype == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev, off = [], bytearray(stride), 0
    for _ in range(height):
        f = raw[off]
        line = bytearray(raw[off + 1:off + 1 + stride])
        off += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + ((a + b) >> 1)) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def pixels(png):
    width, height, bpp, rows = png
    for y in range(height):
        row = rows[y]
        for x in range(width):
            yield x, y, row[x * bpp], row[x * bpp + 1], row[x * bpp + 2]


# Page colours: object steel blue (79,127,192), hand orange (217,130,43) / (224,160,64), white
# background. Shading scales all channels, antialiasing blends towards white; both keep the
# sign and most of the size of these channel differences.
def is_object(r, g, b):
    return b - r > 40 and b >= g


def is_hand(r, g, b):
    return r - b > 60 and r >= g


# ---- geometry, independent of the page writer ----
def quat_to_matrix(q):
    w, x, y, z = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def rpy_to_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def apply(R, t, p):
    return [sum(R[i][k] * p[k] for k in range(3)) + t[i] for i in range(3)]


def compose(R1, t1, R2, t2):
    R = [[sum(R1[i][k] * R2[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return R, apply(R1, t1, t2)


def read_stl_vertices(path):
    data = open(path, "rb").read()
    (n,) = struct.unpack("<I", data[80:84])
    assert len(data) == 84 + 50 * n, "expected a binary STL"
    out = []
    for i in range(n):
        v = struct.unpack("<12f", data[84 + 50 * i:84 + 50 * i + 48])
        out += [v[3:6], v[6:9], v[9:12]]
    return out


def link_visuals(urdf_path):
    """{link: (mesh path, R_LV, t_LV, scale)} from the URDF's <visual> elements."""
    root = ET.parse(urdf_path).getroot()
    out = {}
    for link in root.findall("link"):
        visual = link.find("visual")
        if visual is None or visual.find("geometry/mesh") is None:
            continue
        mesh = visual.find("geometry/mesh")
        origin = visual.find("origin")
        xyz = [float(v) for v in (origin.get("xyz", "0 0 0") if origin is not None
                                  else "0 0 0").split()]
        rpy = [float(v) for v in (origin.get("rpy", "0 0 0") if origin is not None
                                  else "0 0 0").split()]
        scale = [float(v) for v in mesh.get("scale", "1 1 1").split()]
        path = os.path.join(os.path.dirname(urdf_path), mesh.get("filename"))
        out[link.get("name")] = (path, rpy_to_matrix(*rpy), xyz, scale)
    return out


class Camera:
    """three.js PerspectiveCamera.lookAt(target) with `up`, vertical fov, viewport w x h."""

    def __init__(self, attrs):
        f = lambda k: [float(v) for v in attrs[k].split(",")]
        self.eye, target, up = f("data-position"), f("data-target"), f("data-up")
        self.fov = float(attrs["data-fov"])
        self.w, self.h = float(attrs["data-width"]), float(attrs["data-height"])
        z = [self.eye[i] - target[i] for i in range(3)]
        z = [c / math.sqrt(sum(v * v for v in z)) for c in z]
        x = [up[1] * z[2] - up[2] * z[1], up[2] * z[0] - up[0] * z[2], up[0] * z[1] - up[1] * z[0]]
        x = [c / math.sqrt(sum(v * v for v in x)) for c in x]
        y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
        self.axes = (x, y, z)

    def project(self, p):
        d = [p[i] - self.eye[i] for i in range(3)]
        xc, yc, zc = (sum(a[i] * d[i] for i in range(3)) for a in self.axes)
        t = math.tan(math.radians(self.fov) / 2)
        ndc_x = xc / (-zc) / (t * self.w / self.h)
        ndc_y = yc / (-zc) / t
        return (ndc_x + 1) / 2 * self.w, (1 - ndc_y) / 2 * self.h


def bbox(points, margin):
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin


def inside(box, x, y):
    return box[0] <= x <= box[2] and box[1] <= y <= box[3]


# ---- running things ----
def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=120, **kw)


def chromium(url, tmp, extra):
    profile = tempfile.mkdtemp(dir=tmp)
    args = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking", "--disable-component-update",
            "--disable-sync", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            "--user-data-dir=" + profile, "--window-size=%d,%d" % (WIDTH, HEIGHT)] + extra + [url]
    return run(args)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    tmp = str(tmp_path_factory.mktemp("viewer"))
    plan_path = os.path.join(tmp, "plan.json")
    with open(plan_path, "w") as f:
        json.dump(plan_json(), f)
    html = os.path.join(tmp, "page.html")
    r = run([BIN, "view", plan_path, "--out", html])
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""
    return tmp, html


def dump_dom(page, hash_=""):
    tmp, html = page
    r = chromium("file://" + html + hash_, tmp, ["--dump-dom"])
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


def screenshot(page, name, hash_):
    tmp, html = page
    png = os.path.join(tmp, name)
    r = chromium("file://" + html + hash_, tmp, ["--screenshot=" + png])
    assert r.returncode == 0 and os.path.exists(png), r.stderr[-2000:]
    return read_png(png)


def camera_from(dom):
    m = re.search(r'<div id="viewer-camera"([^>]*)>', dom)
    assert m, "no #viewer-camera in the page"
    attrs = dict(re.findall(r'(data-[a-z]+)="([^"]*)"', m.group(1)))
    return Camera(attrs)


def test_page_is_self_contained(page):
    _, html = page
    text = open(html, encoding="utf-8").read()
    # No external resources: nothing to fetch when it opens.
    assert not re.search(r'<script[^>]+src=|<link[^>]+href=|https?://[^"\s]*\.(js|css)', text)
    assert "OrbitControls" in text or "orbit" in text.lower()


@pytest.fixture(scope="module")
def dom(page):
    return dump_dom(page)


def test_page_reports_ok_and_shows_the_plan(dom):
    title = re.search(r"<title>([^<]*)</title>", dom).group(1)
    assert title == "trigrasp viewer: ok", title
    facts = dict(re.findall(r'<th>([^<]*)</th><td data-key="[^"]*">([^<]*)</td>', dom))
    assert facts["status"] == "success"
    assert facts["grasp type"] == "pinch"
    assert facts["contacts"] == "3"
    # The page prints 4 significant digits (toPrecision(4)).
    assert float(facts["J"]) == pytest.approx(QUALITY["J"], rel=5e-4)
    assert float(facts["ε (L1)"]) == pytest.approx(QUALITY["epsilon"], rel=5e-4)
    assert float(facts["friction μ"]) == pytest.approx(0.5)


def test_object_and_hand_are_drawn_where_they_project(page, dom):
    # The camera does not depend on which layers are hidden (the page fits object and hand).
    cam = camera_from(dom)
    # --dump-dom lays the page out in a viewport shorter than the screenshot's (window chrome).
    # The page places the camera from the vertical field of view alone while the viewport is
    # wider than tall, so eye and target carry over; project with the screenshot's size.
    assert cam.w >= cam.h and WIDTH >= HEIGHT
    cam.w, cam.h = float(WIDTH), float(HEIGHT)

    # Object: the 8 corners of the box.
    corners = [(sx * BOX[0] / 2, sy * BOX[1] / 2, sz * BOX[2] / 2)
               for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
    obj_box = bbox([cam.project(c) for c in corners], 3)  # 3 px: antialiasing and rounding

    # Hand: link poses from `trigrasp fk`, composed with the wrist pose, link meshes from STL.
    r = run([BIN, "fk", "--hand", "barrett8", "--joints", json.dumps(JOINTS)])
    assert r.returncode == 0, r.stderr
    links = json.loads(r.stdout)["links"]
    R_OH, t_OH = quat_to_matrix(WRIST["quaternion"]), WRIST["position"]
    visuals = link_visuals(os.path.join(SOURCE, "kinematics", "hands", "barrett_hand",
                                        "bh282.urdf"))
    hand_points, link_centres = [], []
    for name, (mesh, R_LV, t_LV, scale) in visuals.items():
        pose = links[name]
        R_OL, t_OL = compose(R_OH, t_OH, quat_to_matrix(pose["quaternion"]), pose["position"])
        R_OV, t_OV = compose(R_OL, t_OL, R_LV, t_LV)
        verts = [apply(R_OV, t_OV, [v[k] * scale[k] for k in range(3)])
                 for v in read_stl_vertices(mesh)]
        hand_points += [cam.project(v) for v in verts]
        c = [sum(v[k] for v in verts) / len(verts) for k in range(3)]
        link_centres.append((name, cam.project(c)))
    hand_box = bbox(hand_points, 3)

    # Object alone.
    png = screenshot(page, "object.png", "#hide=panel,contacts,cones,primitive,hand")
    assert (png[0], png[1]) == (WIDTH, HEIGHT)
    n_in = n_out = n_hand = 0
    for x, y, r_, g, b in pixels(png):
        if is_object(r_, g, b):
            if inside(obj_box, x + 0.5, y + 0.5):
                n_in += 1
            else:
                n_out += 1
        n_hand += is_hand(r_, g, b)
    area = (obj_box[2] - obj_box[0]) * (obj_box[3] - obj_box[1])
    # A box's silhouette (a hexagon here) covers at least half of its bounding rectangle.
    assert n_in >= 0.4 * area, (n_in, area)
    assert n_out <= 0.01 * n_in, (n_out, n_in)
    assert n_hand == 0

    # Hand alone.
    png = screenshot(page, "hand.png", "#hide=panel,contacts,cones,primitive,object")
    mask = set()
    n_in = n_out = n_obj = 0
    for x, y, r_, g, b in pixels(png):
        if is_hand(r_, g, b):
            mask.add((x, y))
            if inside(hand_box, x + 0.5, y + 0.5):
                n_in += 1
            else:
                n_out += 1
        n_obj += is_object(r_, g, b)
    assert n_in > 2000, n_in  # 10 links of 1-9 cm at ~2 px/mm: thousands of pixels
    assert n_out <= 0.01 * n_in, (n_out, n_in)
    assert n_obj == 0
    # Each link's vertex centroid lies inside or next to its solid: hand pixels within 6 px.
    near = 0
    for name, (u, v) in link_centres:
        if any((int(u) + dx, int(v) + dy) in mask for dx in range(-6, 7) for dy in range(-6, 7)):
            near += 1
    assert near >= len(link_centres) - 1, (near, len(link_centres))

    # Everything together: both colours present (for a person: out/…/full.png).
    png = screenshot(page, "full.png", "")
    counts = [0, 0]
    for x, y, r_, g, b in pixels(png):
        counts[0] += is_object(r_, g, b)
        counts[1] += is_hand(r_, g, b)
    assert counts[0] > 1000 and counts[1] > 1000, counts


def test_bad_plan_is_a_usage_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"status": "success", "object": {"source": "box:0.06,0.06"}}')
    r = run([BIN, "view", str(bad), "--out", str(tmp_path / "x.html")])
    assert r.returncode == 2
    assert r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1 and "box" in r.stderr
    assert not (tmp_path / "x.html").exists()


def test_plan_html_writes_a_working_page(tmp_path):
    # `trigrasp plan --html` (scripts/demo's path): the page of a real plan opens without error
    # and shows the plan's status and grasp type.
    out, html = tmp_path / "plan.json", tmp_path / "plan.html"
    r = run([BIN, "plan", "box:0.05,0.05,0.12", "--planner", "random", "--seed", "3",
             "--max-evaluations", "400", "--out", str(out), "--html", str(html)])
    assert r.returncode in (0, 1), r.stderr
    plan = json.loads(out.read_text())
    r = chromium("file://" + str(html), str(tmp_path), ["--dump-dom"])
    assert r.returncode == 0, r.stderr[-2000:]
    assert re.search(r"<title>([^<]*)</title>", r.stdout).group(1) == "trigrasp viewer: ok"
    facts = dict(re.findall(r'<th>([^<]*)</th><td data-key="[^"]*">([^<]*)</td>', r.stdout))
    assert facts["status"] == plan["status"]
    if plan["grasp"] is not None:
        assert facts["grasp type"] == plan["grasp"]["type"]
        assert facts["contacts"] == str(len(plan["grasp"]["contacts"]))


def test_grasp_set_page_has_a_selector(tmp_path):
    # A dataset grasp file (`trigrasp batch`) on one page: #grasp=N shows grasp N of the file
    # (read back with h5py here), with a selector over all of them; another grasp puts the hand
    # elsewhere.
    import h5py  # python3-h5py (scripts/setup)
    out = tmp_path / "data"
    r = run([BIN, "batch", "cylinder:0.03,0.12", "--num-grasps", "4", "--seed", "2", "--quiet",
             "--out", str(out)])
    assert r.returncode == 0, r.stderr
    h5 = out / "000000-cylinder_0.03_0.12-barrett8.h5"
    html = tmp_path / "set.html"
    r = run([BIN, "view", str(h5), "--out", str(html), "--quiet"])
    assert r.returncode == 0, r.stderr
    with h5py.File(h5, "r") as f:
        types = list(f["grasps/type"].asstr()[:])
        J = f["grasps/quality/J"][:]
        offset = f["grasps/contacts/offset"][:]
    assert len(types) == 4
    page = (str(tmp_path), str(html))
    masks = []
    for i in (0, 3):
        dom = dump_dom(page, "#grasp=%d" % i)
        assert re.search(r"<title>([^<]*)</title>", dom).group(1) == "trigrasp viewer: ok"
        facts = dict(re.findall(r'<th>([^<]*)</th><td data-key="[^"]*">([^<]*)</td>', dom))
        assert facts["grasp type"] == types[i]
        assert float(facts["J"]) == pytest.approx(J[i], rel=5e-4)
        assert int(facts["contacts"]) == offset[i + 1] - offset[i]
        options = re.findall(r'<option value="(\d+)"[^>]*>([^<]*)</option>', dom)
        assert [int(v) for v, _ in options] == [0, 1, 2, 3]
        assert options[i][1].startswith("%d: %s" % (i + 1, types[i]))
        png = screenshot(page, "set%d.png" % i, "#grasp=%d&hide=panel,object,contacts,cones,"
                         "primitive" % i)
        masks.append({(x, y) for x, y, r_, g, b in pixels(png) if is_hand(r_, g, b)})
    # The two grasps are >= 1 cm or >= 15 deg apart (or of different types): their hands
    # overlap in less than 90 % of their pixels.
    a, b = masks
    assert len(a) > 1000 and len(b) > 1000
    assert len(a & b) < 0.9 * min(len(a), len(b)), (len(a & b), len(a), len(b))
