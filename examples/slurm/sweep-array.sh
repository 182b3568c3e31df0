#!/bin/bash
# A 20 000-value speed sweep as a Slurm job array: task I of N runs every N-th value starting
# at I (`--shard I/N`), and `facegear merge` joins the shards into the sweep one run would write.
#
#   sbatch examples/slurm/sweep-array.sh                 # from the repository root
#   sbatch --dependency=afterok:<jobid> --wrap 'facegear merge sweep/shard-* --out sweep/merged'
#
# Any setting below can be given at submission, e.g.
#   sbatch --array=0-3 --export=ALL,STEPS=600,OUT=small examples/slurm/sweep-array.sh
# (.ci/slurm-roundtrip submits this very file on a single-node cluster and checks that the
# merged shards equal one unsharded run, byte for byte).
#SBATCH --job-name=facegear-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=8
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=sweep-%A_%a.log
set -euo pipefail
FACEGEAR="${FACEGEAR:-facegear}"
CONFIG="${CONFIG:-examples/seed-helicopter.toml}"
TABLE="${TABLE:-examples/seed-helicopter-stiffness-synthetic.csv}"
FROM_RPM="${FROM_RPM:-1000}"
TO_RPM="${TO_RPM:-12000}"
STEPS="${STEPS:-20000}"
OUT="${OUT:-sweep}"
# More bifurcation flags, e.g. "--transient-periods 300 --record-periods 100".
EXTRA="${EXTRA:-}"
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
# The array is 0..N-1, so its task count is the number of shards.
N="${SLURM_ARRAY_TASK_COUNT}"
I="${SLURM_ARRAY_TASK_ID}"
# --resume: a requeued or preempted task continues where it stopped.
# shellcheck disable=SC2086  # EXTRA is a list of flags
"${FACEGEAR}" bifurcation --config "${CONFIG}" --table "${TABLE}" \
  --param speed-rpm --from "${FROM_RPM}" --to "${TO_RPM}" --steps "${STEPS}" ${EXTRA} \
  --shard "${I}/${N}" --resume --out "${OUT}/shard-${I}"
