#!/usr/bin/env bash
# A Slurm array job that builds a grasp dataset: each array task runs `trigrasp batch` on its
# deterministic shard of the manifest (`--shard i/N`: task i of N takes the objects whose line
# number modulo N is i) and writes its own shard folder; `trigrasp dataset merge` joins the
# shards afterwards.
#
#   sbatch --array=0-15 --cpus-per-task=8 scripts/slurm/trigrasp-batch.sbatch \
#          MANIFEST OUTPUT_DIR [HANDS [K [extra trigrasp batch options...]]]
#   trigrasp dataset merge OUTPUT_DIR/shards/* --out OUTPUT_DIR/merged   # when all tasks are done
#
#   MANIFEST     one object per line (path, primitive spec or bundled name, optional scale)
#   OUTPUT_DIR   on a filesystem every node sees; task i writes OUTPUT_DIR/shards/<i>-of-<N>/
#   HANDS        comma-separated hands (default barrett8)
#   K            grasps per object and hand (default 64)
#   threads per task: --cpus-per-task (SLURM_CPUS_PER_TASK; 1 when unset)
#   TRIGRASP     the trigrasp executable (default: `trigrasp` on PATH)
# Resubmitting the same command resumes: finished objects are skipped, partial ones redone.
#SBATCH --job-name=trigrasp-batch
#SBATCH --output=trigrasp-batch.%A_%a.log
#SBATCH --cpus-per-task=1
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-<N-1> $0 MANIFEST OUTPUT_DIR [HANDS [K [options...]]]" >&2
  exit 2
fi
manifest="$1"
out="$2"
hands="${3:-barrett8}"
k="${4:-64}"
shift $(($# < 4 ? $# : 4))

: "${SLURM_ARRAY_TASK_ID:?submit as an array job: sbatch --array=0-<N-1> ...}"
: "${SLURM_ARRAY_TASK_COUNT:?submit as an array job: sbatch --array=0-<N-1> ...}"
# Shard index from 0 whatever the array's first index (--array=1-16 works too); step 1 only.
[ "${SLURM_ARRAY_TASK_STEP:-1}" = 1 ] || { echo "use an array with step 1" >&2; exit 2; }
i=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
n="$SLURM_ARRAY_TASK_COUNT"

exec "${TRIGRASP:-trigrasp}" batch --manifest "$manifest" --hands "$hands" --num-grasps "$k" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --shard "$i/$n" --out "$out/shards/$i-of-$n" "$@"
