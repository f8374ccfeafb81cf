#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# One task of a HandProbe job array: runs `handprobe COMMAND... --shard K/N` with
# K = SLURM_ARRAY_TASK_ID + 1 and N = SLURM_ARRAY_TASK_COUNT, so an array of N tasks
# (--array=0-<N-1>) covers the batch command's work exactly once. submit.sh submits it
# together with the merge job (handprobe-merge.sbatch). Edit the resources to your cluster.
#
#   sbatch --array=0-15 handprobe-array.sbatch embed --checkpoint tsc.pt \
#       --project kitchen.handprobe --out emb.npy
#
#SBATCH --job-name=handprobe
#SBATCH --cpus-per-task=8
#SBATCH --mem=16G
#SBATCH --time=08:00:00
#SBATCH --output=handprobe-%A_%a.log
set -euo pipefail

if [[ -z "${SLURM_ARRAY_TASK_ID:-}" || -z "${SLURM_ARRAY_TASK_COUNT:-}" ]]; then
    echo "handprobe-array.sbatch: submit as a job array (sbatch --array=0-<N-1> ...)" >&2
    exit 2
fi
if [[ $# -eq 0 ]]; then
    echo "handprobe-array.sbatch: name the handprobe command to run, e.g. embed ..." >&2
    exit 2
fi

handprobe=${HANDPROBE:-handprobe}
shard="$((SLURM_ARRAY_TASK_ID + 1))/${SLURM_ARRAY_TASK_COUNT}"
echo "handprobe $* --shard ${shard} on $(hostname)" >&2
exec "${handprobe}" "$@" --shard "${shard}" --quiet
