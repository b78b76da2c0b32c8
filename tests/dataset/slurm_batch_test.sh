#!/usr/bin/env bash
# A real Slurm array job builds a dataset: scripts/slurm/local-cluster starts a private
# single-node cluster, scripts/slurm/trigrasp-batch.sbatch runs as a 4-task array
# (sbatch --wait --array=0-3) over a small manifest (primitives and two YCB scans), the shards
# are merged with `trigrasp dataset merge`, and the merged dataset must equal a single-process run
# of the same manifest grasp for grasp (compare_datasets.py, read with h5py). The cluster is
# stopped whatever happens (the harness's trap). Fails, never skips, when the cluster cannot run.
#   slurm_batch_test.sh TRIGRASP SOURCE_DIR
set -euo pipefail
trigrasp="$1"
src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/slurm_batch_test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"

cat >"$work/objects.txt" <<'LIST'
box:0.06,0.05,0.12
sphere:0.04
cylinder:0.03,0.12
013_apple
cone:0.04,0.01,0.15
005_tomato_soup_can
LIST
options=(--planner random --seed 4)

"$trigrasp" batch --manifest "$work/objects.txt" --hands barrett8 --num-grasps 8 "${options[@]}" \
  --threads 2 --quiet --out "$work/single" >/dev/null

TRIGRASP="$trigrasp" "$src/scripts/slurm/local-cluster" -- \
  sbatch --quiet --wait --array=0-3 --chdir="$work" --output="$work/task.%a.log" \
  "$src/scripts/slurm/trigrasp-batch.sbatch" "$work/objects.txt" "$work/out" barrett8 8 \
  "${options[@]}" --quiet ||
  { echo "FAIL: the array job failed; task logs:" >&2; tail -n 20 "$work"/task.*.log >&2 || true; exit 1; }

shards=("$work"/out/shards/*)
[ "${#shards[@]}" = 4 ] || { echo "FAIL: ${#shards[@]} shard folders, expected 4" >&2; exit 1; }
"$trigrasp" dataset merge "${shards[@]}" --out "$work/merged" >/dev/null
/usr/bin/python3 "$src/tests/dataset/compare_datasets.py" "$work/single" "$work/merged"
