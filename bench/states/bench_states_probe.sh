#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Linear-probe state mAP of TSC, TSC+OHC and SimCLR trunks trained for a short budget on the
# synthetic world, next to the same trunk at random init (reference.md §4.2-4.3; issue #5
# "Checks that the learning is real"). Held-out synthetic participants: the probe is fitted on
# the train participants' crops and scored on the test participants' (`--split test`).
#
# Usage: bench_states_probe.sh HANDPROBE [DEMO_DIR] [--methods "tsc tsc+ohc simclr"]
#                              [--epochs 6] [--batch 32] [--image-size 96] [--runs 3]
# DEMO_DIR is a folder made by `handprobe demo` (made here, without --fast, when missing); the
# checkpoints go to DEMO_DIR/bench-probe/. Prints one table and writes DEMO_DIR/bench-probe.json.
set -euo pipefail

hp=${1:?usage: bench_states_probe.sh HANDPROBE [DEMO_DIR] [options]}
shift
demo=/tmp/handprobe-bench-probe
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then
    demo=$1
    shift
fi
methods="tsc tsc+ohc simclr"
epochs=6 batch=32 size=96 runs=3 seed=0
while [ $# -gt 0 ]; do
    case $1 in
    --methods) methods=$2 ;;
    --epochs) epochs=$2 ;;
    --batch) batch=$2 ;;
    --image-size) size=$2 ;;
    --runs) runs=$2 ;;
    *) echo "bench_states_probe.sh: unknown option $1" >&2; exit 2 ;;
    esac
    shift 2
done

[ -f "$demo/demo.handprobe" ] || "$hp" demo --out "$demo" --quiet
project=$demo/demo.handprobe
states=$demo/states
[ -f "$states/labels.csv" ] || "$hp" states crops --quiet --labels "$demo/synth/ground_truth/states.csv" \
    --project "$project" --out "$states"
out=$demo/bench-probe
mkdir -p "$out"

probe() { # extra eval-states arguments...
    "$hp" eval states --quiet --json --labels "$states/labels.csv" --split test \
        --crops "$states/crops" --runs "$runs" --probe-epochs 25 --project "$project" "$@" |
        /usr/bin/python3 -c 'import json,sys; print("%.1f" % (100 * json.load(sys.stdin)["mAP"]))'
}

random=$(probe --random-init --seed "$seed" --image-size "$size")
printf '%-12s %12s %12s %10s\n' method trained random-init seconds
json="{\"random_init_map\": $random,"
for m in $methods; do
    ckpt=$out/${m/+/-}.pt
    t0=$SECONDS
    [ -f "$ckpt" ] || "$hp" train states --quiet --json --method "$m" --project "$project" \
        --out "$ckpt" --epochs "$epochs" --batch "$batch" --image-size "$size" --lr 3e-4 \
        --seed "$seed" --checkpoint-every "$epochs" --keep-every 0 >/dev/null
    seconds=$((SECONDS - t0))
    trained=$(probe --checkpoint "$ckpt")
    printf '%-12s %11s%% %11s%% %10s\n' "$m" "$trained" "$random" "$seconds"
    json+="\"$m\": {\"trained_map\": $trained, \"train_seconds\": $seconds},"
done
echo "${json%,}}" >"$demo/bench-probe.json"
