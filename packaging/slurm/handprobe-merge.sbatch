#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The merge step after a HandProbe job array: `handprobe merge-shards ARGS... --shards N`
# with N in HANDPROBE_SHARDS. submit.sh runs it once every array task has succeeded
# (--dependency=afterok); it fails, listing what is missing, when a part is incomplete.
#
#SBATCH --job-name=handprobe-merge
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=01:00:00
#SBATCH --output=handprobe-merge-%j.log
set -euo pipefail

if [[ -z "${HANDPROBE_SHARDS:-}" ]]; then
    echo "handprobe-merge.sbatch: set HANDPROBE_SHARDS=N (submit.sh does)" >&2
    exit 2
fi
handprobe=${HANDPROBE:-handprobe}
exec "${handprobe}" merge-shards "$@" --shards "${HANDPROBE_SHARDS}"
