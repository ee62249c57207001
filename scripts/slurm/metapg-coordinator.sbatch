#!/bin/bash
# The coordinator of a metapg experiment on a PostgreSQL store: runs the evolution (NSGA-II,
# the generations, meta-validation) and starts no workers of its own; the job array of
# metapg-workers.sbatch evaluates. It needs one core and little memory. Resubmitting it
# (after a time limit, a preemption or a crash) resumes the experiment. docs/CLUSTER.md.
#
#   METAPG_STORE='postgresql://db.example.org/metapg?experiment=cartpole1' \
#   METAPG_CONFIG=configs/paper/cartpole.toml METAPG_OUT=runs/cartpole1 \
#     sbatch scripts/slurm/metapg-coordinator.sbatch
#SBATCH --job-name=metapg-coordinator
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=7-00:00:00
#SBATCH --requeue
#SBATCH --output=metapg-coordinator-%j.log
set -euo pipefail
: "${METAPG_STORE:?set METAPG_STORE to the postgresql:// URI of the experiment}"
: "${METAPG_OUT:?set METAPG_OUT to the output directory (pareto.json, graphs/)}"
metapg=${METAPG:-metapg}
if [ -f "$METAPG_OUT/config.toml" ]; then
  # started before: the store holds the config
  exec "$metapg" evolve --resume --out "$METAPG_OUT" --store "$METAPG_STORE" --workers 0
fi
: "${METAPG_CONFIG:?set METAPG_CONFIG to the experiment file}"
exec "$metapg" evolve "$METAPG_CONFIG" --out "$METAPG_OUT" --store "$METAPG_STORE" --workers 0
