#!/usr/bin/env bash
# kill -9 in the middle of `trigrasp batch`, then the same command again: the final dataset equals
# an uninterrupted run's, grasp for grasp (compare_datasets.py, read with h5py), and no temporary
# file is left. Fails when the kill did not land mid-run (the run had already finished, or had
# not finished any object yet).
#   batch_kill_test.sh TRIGRASP COMPARE_DATASETS
set -euo pipefail
trigrasp="$1"
compare="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/batch_kill_test.XXXXXX")"
trap 'rm -rf "$work"' EXIT

cat >"$work/objects.txt" <<'LIST'
box:0.06,0.05,0.12
sphere:0.04
cylinder:0.03,0.12
cone:0.04,0.01,0.15
013_apple
box:0.05,0.05,0.05
cylinder:0.04,0.08
sphere:0.03
003_cracker_box 0.8
cylinder:0.025,0.15
LIST
args=(batch --manifest "$work/objects.txt" --planner random --num-grasps 6 --seed 2 --threads 1
      --quiet)

"$trigrasp" "${args[@]}" --out "$work/reference" >/dev/null
total=$(($(wc -l <"$work/reference/index.csv") - 1))

# Start, wait until some (not all) objects are done, kill -9.
"$trigrasp" "${args[@]}" --out "$work/killed" >/dev/null &
pid=$!
rows=0
for _ in $(seq 1 600); do
  if [ -f "$work/killed/index.csv" ]; then rows=$(($(wc -l <"$work/killed/index.csv") - 1)); fi
  [ "$rows" -ge 2 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -KILL "$pid" 2>/dev/null || true
status=0
wait "$pid" || status=$?
[ "$status" = 137 ] || { echo "FAIL: the run was not killed mid-run (exit $status)" >&2; exit 1; }
done_rows=$(($(wc -l <"$work/killed/index.csv") - 1))
[ "$done_rows" -lt "$total" ] || { echo "FAIL: all $total rows were done before the kill" >&2; exit 1; }
echo "killed after $done_rows of $total objects"

"$trigrasp" "${args[@]}" --out "$work/killed" >"$work/resume.json"
grep -q "\"objects_skipped\": $done_rows" "$work/resume.json" ||
  { echo "FAIL: resume did not skip the $done_rows finished objects:" >&2; cat "$work/resume.json" >&2; exit 1; }
if ls "$work/killed" | grep -q '\.tmp\.'; then echo "FAIL: temporaries left" >&2; exit 1; fi
/usr/bin/python3 "$compare" "$work/reference" "$work/killed"
