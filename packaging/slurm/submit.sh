#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Submits a HandProbe batch command as a Slurm job array of N shards plus the merge job that
# runs after all of them succeeded. Prints the two job ids.
#
#   packaging/slurm/submit.sh -n 16 -m "--kind embed --out emb.npy --project k.handprobe" \
#       -- embed --checkpoint tsc.pt --project k.handprobe --out emb.npy
#
# Options: -n N shards (required), -m "ARGS" arguments of `handprobe merge-shards` (without
# --shards; none: no merge job), -s "ARGS" extra sbatch options for both jobs (-p gpu ...).
# HANDPROBE=/path/to/handprobe selects the binary (default: handprobe on PATH).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
shards=""
merge=""
extra=""
usage() {
    sed -n '3,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
    exit 2
}
while getopts "n:m:s:h" opt; do
    case "${opt}" in
    n) shards=${OPTARG} ;;
    m) merge=${OPTARG} ;;
    s) extra=${OPTARG} ;;
    *) usage ;;
    esac
done
shift $((OPTIND - 1))
[[ "${1:-}" == "--" ]] && shift
if ! [[ "${shards}" =~ ^[1-9][0-9]*$ ]] || [[ $# -eq 0 ]]; then
    usage
fi

# shellcheck disable=SC2086 # $extra and $merge are word lists on purpose
array=$(sbatch --parsable ${extra} --array="0-$((shards - 1))" \
    "${here}/handprobe-array.sbatch" "$@")
echo "array job ${array}: handprobe $* --shard K/${shards}"
if [[ -n "${merge}" ]]; then
    # shellcheck disable=SC2086
    merged=$(sbatch --parsable ${extra} --dependency="afterok:${array%%;*}" \
        --export="ALL,HANDPROBE_SHARDS=${shards}" "${here}/handprobe-merge.sbatch" ${merge})
    echo "merge job ${merged}: handprobe merge-shards ${merge} --shards ${shards}"
fi
