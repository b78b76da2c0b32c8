#!/usr/bin/env bash
# Installs the build into a fresh prefix and uses it the way another project would:
#  1. the layout: libraries, headers under include/trigrasp/, the CLI, the data folder, the
#     package config;
#  2. a project of its own (tests/install/consumer) configured with find_package(trigrasp),
#     linked against trigrasp::planning, and run from another folder: it plans a grasp of a
#     bundled object by name;
#  3. the installed `trigrasp` run from another folder: plan (its hand found in the prefix's
#     data folder, not the build tree's), view;
#  4. the installed Python module imported from the prefix, planning a bundled object.
# usage: install_test.sh BUILD SOURCE CMAKE CXX CC CXX_FLAGS PYTHON PYTHON_DIR PYTHON_PRELOAD
set -euo pipefail
build=$1 src=$2 cmake=$3 cxx=$4 cc=$5 flags=$6 python=$7 python_dir=$8 python_preload=$9
work=$(mktemp -d "${TMPDIR:-/tmp}/trigrasp_install.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"
for f in bin/trigrasp lib/cmake/trigrasp/trigrasp-config.cmake \
         lib/cmake/trigrasp/trigrasp-config-version.cmake lib/cmake/trigrasp/trigrasp-targets.cmake \
         lib/libtrigrasp_planning.a include/trigrasp/planning/planner.h \
         include/trigrasp/meshes/object_model.h share/trigrasp/kinematics/hands/barrett8.json \
         share/trigrasp/kinematics/hands/barrett_hand/bh282.urdf \
         share/trigrasp/meshes/data/ycb/005_tomato_soup_can.obj; do
  [ -e "$prefix/$f" ] || fail "$f was not installed"
done

# 2. Another project against the installed package.
"$cmake" -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "find_package(trigrasp) failed"; }
"$cmake" --build "$work/consumer" > "$work/build.log" 2>&1 ||
  { tail -30 "$work/build.log" >&2; fail "the consumer did not build"; }
mkdir "$work/elsewhere"
cd "$work/elsewhere"
TRIGRASP_DATA_DIR="$prefix/share/trigrasp" "$work/consumer/plan_bundled_object" 005_tomato_soup_can ||
  fail "the consumer found no grasp"

# 3. The installed command line, from another folder, finds its own data folder.
env -u TRIGRASP_DATA_DIR "$prefix/bin/trigrasp" plan 005_tomato_soup_can --max-evaluations 300 \
  --out plan.json --quiet || fail "installed trigrasp plan failed"
grep -q "\"description\": \"$prefix/share/trigrasp/kinematics/hands/barrett8.json\"" plan.json ||
  fail "the installed trigrasp did not use the prefix's hands: $(grep description plan.json)"
env -u TRIGRASP_DATA_DIR "$prefix/bin/trigrasp" view plan.json --quiet || fail "view failed"
[ -s plan.html ] || fail "view wrote no page"

# 4. The installed Python module.
if [ -n "$python_dir" ]; then
  env -u TRIGRASP_DATA_DIR PYTHONPATH="$prefix/$python_dir" LD_PRELOAD="$python_preload" \
    "$python" - "$prefix" <<'PY' || fail "the installed Python module failed"
import sys
import trigrasp
prefix = sys.argv[1]
assert trigrasp.__file__.startswith(prefix), trigrasp.__file__
plan = trigrasp.plan("013_apple", max_evaluations=300)
assert plan.success, plan.message
hand_files = plan.to_dict()["hand_files"]
assert hand_files["description"].startswith(prefix + "/share/trigrasp/"), hand_files
print("python:", plan.message)
PY
fi
echo "install_test: ok"
