#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The two set-up commands of the README, on a fresh Debian 12 machine (as root or with sudo):
#   ./packaging/dev.sh run   install packages, build (Release, build/), run `handprobe demo`
#                            and open the GUI on the demo project when a display is available
#   ./packaging/dev.sh test  install packages, build, run the whole test suite (ctest), then the
#                            engine and db unit tests again under ASan+UBSan (build-asan/)
# Extra arguments after `run` go to `handprobe demo` (e.g. --out DIR).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${HP_BUILD_DIR:-$here/build}

# Debian 12 packages: build dependencies, then what tests and benchmarks use.
packages=(
    cmake ninja-build g++ pkg-config git
    qt6-base-dev qt6-svg-dev libqcustomplot-dev
    libopencv-dev libtorch-dev libeigen3-dev libsqlite3-dev liblzma-dev nlohmann-json3-dev libdeflate-dev
    libjpeg62-turbo-dev
    libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
    libopenblas0-pthread libgoogle-perftools-dev libbenchmark-dev libfaiss-dev
    xvfb xauth dpkg-dev desktop-file-utils appstream
    python3 python3-numpy python3-protobuf python3-pil python3-scipy python3-sklearn python3-torch python3-torchvision
)

say() { printf 'dev.sh: %s\n' "$*" >&2; }

install_packages() {
    local missing=()
    for p in "${packages[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    say "installing ${#missing[@]} Debian packages: ${missing[*]}"
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
        "${missing[@]}" >/dev/null
}

build() {
    local t0=$SECONDS
    cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
    say "configured in $((SECONDS - t0)) s"
    t0=$SECONDS
    cmake --build "$build_dir" -j "$(nproc)"
    say "built in $((SECONDS - t0)) s"
}

case "${1:-}" in
run)
    shift
    install_packages
    build
    out=handprobe-demo
    args=("$@")
    for ((i = 0; i < ${#args[@]}; i++)); do
        [ "${args[i]}" = "--out" ] && out=${args[i + 1]:-$out}
    done
    "$build_dir/app/handprobe" demo "$@"
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
        exec "$build_dir/app/handprobe" gui --project "$out/demo.handprobe" --view browser
    fi
    say "no display: open the GUI later with $build_dir/app/handprobe gui --project $out/demo.handprobe --view browser"
    ;;
test)
    install_packages
    build
    t0=$SECONDS
    ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"
    say "tests ran in $((SECONDS - t0)) s"
    # The engine and db unit tests once more under AddressSanitizer + UBSan.
    t0=$SECONDS
    (cd "$here" && cmake --preset asan >/dev/null && cmake --build --preset asan -j "$(nproc)" \
        && ctest --preset asan -j "$(nproc)")
    say "sanitizer build and tests ran in $((SECONDS - t0)) s"
    ;;
*)
    echo "usage: $0 run [demo options] | test" >&2
    exit 2
    ;;
esac
