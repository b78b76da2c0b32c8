#!/usr/bin/python3
"""Compares two dataset folders grasp for grasp, reading the files with h5py (independently of
the C++ reader):
    compare_datasets.py A B
Equal when dataset.json has the same settings and objects, index.csv the same rows (all columns
but time_s), and every grasp file the same datasets bit for bit (and the same attributes, but for
/stats: timings differ between runs). Exit 0 equal, 1 different (the first difference on
stderr), 2 bad usage."""

import csv
import json
import os
import sys

import h5py
import numpy as np


def fail(msg):
    print("compare_datasets: " + msg, file=sys.stderr)
    sys.exit(1)


def index_rows(folder):
    with open(os.path.join(folder, "index.csv"), newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r.pop("time_s")
    return rows


def h5_items(path):
    """Every dataset (as bytes of its values) and attribute of a file, by name, /stats aside."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if name == "stats" or name.startswith("stats/"):
                return
            for k, v in obj.attrs.items():
                out["%s@%s" % (name, k)] = repr(v)
            if isinstance(obj, h5py.Dataset):
                data = obj[()]
                if data.dtype.kind == "O":
                    out[name] = repr([x for x in data.tolist()])
                else:
                    out[name] = (str(data.dtype), data.shape, np.ascontiguousarray(data).tobytes())
        for k, v in f.attrs.items():
            out["/@" + k] = repr(v)
        f.visititems(visit)
    return out


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    a, b = sys.argv[1], sys.argv[2]
    ja = json.load(open(os.path.join(a, "dataset.json")))
    jb = json.load(open(os.path.join(b, "dataset.json")))
    for key in ("settings", "objects", "shard"):
        if ja[key] != jb[key]:
            fail("dataset.json %s differs" % key)
    ra, rb = index_rows(a), index_rows(b)
    if ra != rb:
        for x, y in zip(ra, rb):
            if x != y:
                fail("index row differs:\n  %s\n  %s" % (x, y))
        fail("index has %d rows in %s, %d in %s" % (len(ra), a, len(rb), b))
    files = 0
    for r in ra:
        if not r["file"]:
            continue
        fa, fb = h5_items(os.path.join(a, r["file"])), h5_items(os.path.join(b, r["file"]))
        if fa.keys() != fb.keys():
            fail("%s: different datasets/attributes: %s" % (r["file"], sorted(fa.keys() ^ fb.keys())))
        for k in fa:
            if fa[k] != fb[k]:
                fail("%s: %s differs" % (r["file"], k))
        files += 1
    grasps = sum(int(r["num_grasps"]) for r in ra)
    print("compare_datasets: equal (%d rows, %d files, %d grasps)" % (len(ra), files, grasps))


if __name__ == "__main__":
    main()
