#!/usr/bin/env bash
# A whole campaign as one Slurm batch job (docs/cluster.md): make runs in the
# job's batch step, and every run is a job step of its own on one of the
# job's CPUs, JOBS=$SLURM_NTASKS of them side by side. Submit from the
# project's directory: the job runs there (sbatch's default), so OUT and its
# logs land where a local campaign puts them. Arguments: make's, the target
# first; defaults below, overridden on sbatch's command line.
#   sbatch pipelines/slurm-campaign.sbatch uniform
#   sbatch -n 32 -t 2-00:00:00 pipelines/slurm-campaign.sbatch uniform PRESET=paper
#SBATCH --job-name=vibrotemp
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=01:00:00
set -euo pipefail
[[ -f Makefile.pipeline ]] ||
    { echo "slurm-campaign: error: no Makefile.pipeline in $PWD: submit from the vibrotemp directory" >&2; exit 2; }
[[ -n ${SLURM_NTASKS:-} ]] || { echo "slurm-campaign: error: not in a Slurm job: submit with sbatch" >&2; exit 2; }
[[ $# -gt 0 ]] || set -- uniform
# --exact: each step gets its one CPU and no more, so the steps run side by
# side (docs/cluster.md). exec: make itself gets the job's signals.
exec make -f Makefile.pipeline JOBS="$SLURM_NTASKS" RUNNER='srun --exact -n1 -c1' "$@"
