#!/usr/bin/env bash
# scripts/slurm/local-cluster runs a real 4-task array job (sbatch --wait --array=0-3): every task
# runs once and sees its own SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT = 4; afterwards none
# of the daemons it started is alive and its state folder is gone. Fails (never skips) when the
# cluster cannot start here, with the harness's reason.
#   local_cluster_test.sh HARNESS
set -euo pipefail
harness="$1"
work="$(mktemp -d "${TMPDIR:-/tmp}/local_cluster_test.XXXXXX")"
trap 'rm -rf "$work"' EXIT

"$harness" -- bash -c '
  set -e
  echo "$LOCAL_CLUSTER_PIDS" >"$0/pids"
  echo "$LOCAL_CLUSTER_DIR" >"$0/dir"
  sbatch --quiet --wait --array=0-3 --chdir="$0" --output="$0/log.%a" \
    --wrap "echo \$SLURM_ARRAY_TASK_ID \$SLURM_ARRAY_TASK_COUNT >task.\$SLURM_ARRAY_TASK_ID"
' "$work"

for i in 0 1 2 3; do
  [ -f "$work/task.$i" ] || { echo "FAIL: task $i did not run" >&2; exit 1; }
  got="$(cat "$work/task.$i")"
  [ "$got" = "$i 4" ] || { echo "FAIL: task $i saw '$got', expected '$i 4'" >&2; exit 1; }
done
n="$(ls "$work" | grep -c '^task\.')"
[ "$n" = 4 ] || { echo "FAIL: $n task outputs, expected 4" >&2; exit 1; }
read -r -a pids <"$work/pids"
[ "${#pids[@]}" = 3 ] || { echo "FAIL: expected 3 daemon PIDs, got '${pids[*]}'" >&2; exit 1; }
for pid in "${pids[@]}"; do
  if kill -0 "$pid" 2>/dev/null && grep -qE 'munged|slurm' "/proc/$pid/cmdline" 2>/dev/null; then
    echo "FAIL: daemon $pid still running" >&2
    exit 1
  fi
done
state="$(cat "$work/dir")"
[ ! -e "$state" ] || { echo "FAIL: $state still exists" >&2; exit 1; }
echo "local-cluster: 4 array tasks ran; daemons ${pids[*]} stopped; $state removed"
