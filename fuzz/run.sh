#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the libFuzzer harnesses with clang and runs each for SECONDS (default 60), one after
# the other (the machine's cores are shared). Seeds: fuzz/corpus/, the synthetic fixtures in
# tests/data/io and the ACP pickles of ../shared/data when present. The growing corpora and
# any crash files stay in $HP_FUZZ_DIR (default build-fuzz/) for the next run.
#   fuzz/run.sh [SECONDS] [pickle|hoa|npy|xz|csv|png|coco ...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(pickle hoa npy xz csv png coco)
build=${HP_FUZZ_DIR:-$here/build-fuzz}
shared=${HP_SHARED_DATA:-$here/../shared/data}

if ! command -v clang++ >/dev/null; then
    echo "fuzz/run.sh: clang++ not found (apt-get install clang); skipping" >&2
    exit 0
fi
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DHP_BUILD_FUZZ=ON \
    -DHP_BUILD_TESTS=OFF -DHP_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target "${targets[@]/#/fuzz_}"

seed() { # seed NAME FILES...: copy seed files into the working corpus
    local dir=$build/corpus/$1
    shift
    mkdir -p "$dir"
    for f in "$@"; do [ -f "$f" ] && cp -n "$f" "$dir/" || true; done
}
seed pickle "$here"/tests/data/io/*.pkl "$shared"/acp-demo/*.pkl
seed hoa "$here"/fuzz/corpus/hoa/*
seed npy "$here"/tests/data/io/*.npy
seed xz "$here"/tests/data/io/*.xz
seed csv "$here"/fuzz/corpus/csv/*
seed coco "$here"/fuzz/corpus/coco/*
seed png $(ls "$shared"/epic-roi/roi-data/GT20_cat4/*.png 2>/dev/null | head -n 20)
# Real CSVs are larger than -max_len: seed with their first lines.
for f in "$shared"/epic-kitchens/*.csv "$shared"/gao/labels_test.csv; do
    [ -f "$f" ] && head -n 30 "$f" >"$build/corpus/csv/head_$(basename "$f")" || true
done

status=0
for t in "${targets[@]}"; do
    mkdir -p "$build/crashes/$t"
    echo "fuzz/run.sh: fuzz_$t for $seconds s" >&2
    "$build/fuzz/fuzz_$t" "$build/corpus/$t" -max_total_time="$seconds" -max_len=65536 \
        -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
        -artifact_prefix="$build/crashes/$t/" 2>"$build/fuzz_$t.log" || status=1
    grep -E '^(#[0-9]+ *DONE|stat::number_of_executed_units|stat::peak_rss_mb)|cov:' \
        "$build/fuzz_$t.log" | tail -n 3 >&2
    ls "$build/crashes/$t" | sed "s|^|fuzz/run.sh: finding: $build/crashes/$t/|" >&2
done
exit $status
