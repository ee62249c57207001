#!/bin/bash
# Workers of a metapg experiment on a PostgreSQL store, as a Slurm job array: each array task
# is one `metapg worker` that claims and evaluates jobs until the experiment is finished
# (then it exits 0) or Slurm stops it (preemption or the time limit send SIGTERM: the worker
# gives its job back without charging an attempt and exits 0). docs/CLUSTER.md.
#
#   METAPG_STORE='postgresql://db.example.org/metapg?experiment=cartpole1' \
#     sbatch --array=0-63 scripts/slurm/metapg-workers.sbatch
#
# The password comes from ~/.pgpass or PGPASSWORD, never from the URI. METAPG names the
# metapg binary (default: metapg on PATH).
#SBATCH --job-name=metapg-workers
#SBATCH --array=0-15
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=2G
#SBATCH --time=24:00:00
#SBATCH --requeue
#SBATCH --output=metapg-worker-%A_%a.log
set -euo pipefail
: "${METAPG_STORE:?set METAPG_STORE to the postgresql:// URI of the experiment}"
# one name per array task; a requeued task reuses it, and the claim's fencing token keeps
# its old claims apart
name="slurm-${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:-0}}-${SLURM_ARRAY_TASK_ID:-0}@$(hostname -s)"
# exec: Slurm's SIGTERM reaches the worker itself
exec "${METAPG:-metapg}" worker --store "$METAPG_STORE" --name "$name" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"
