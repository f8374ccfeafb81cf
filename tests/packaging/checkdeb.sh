#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the .deb with CPack, unpacks it into a scratch root with dpkg -x, and runs the
# installed binary from there: --version and a headless command.
set -euo pipefail
build=$1
version=$2
deb=$build/handprobe_${version}_amd64.deb
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

(cd "$build" && cpack -G DEB >"$scratch/cpack.log" 2>&1) || { cat "$scratch/cpack.log"; exit 1; }
[ -f "$deb" ] || { echo "missing $deb"; exit 1; }

depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libqt6widgets6 libtorch libsqlite3; do
    grep -q "$lib" <<<"$depends" || { echo "Depends lacks $lib"; exit 1; }
done

root=$scratch/root
dpkg-deb -x "$deb" "$root"
for f in usr/bin/handprobe usr/share/applications/org.handprobe.HandProbe.desktop \
         usr/share/metainfo/org.handprobe.HandProbe.metainfo.xml \
         usr/share/icons/hicolor/scalable/apps/org.handprobe.HandProbe.svg \
         usr/share/icons/hicolor/256x256/apps/org.handprobe.HandProbe.png \
         usr/share/man/man1/handprobe.1 usr/share/bash-completion/completions/handprobe; do
    [ -e "$root/$f" ] || { echo "package lacks /$f"; exit 1; }
done

"$root/usr/bin/handprobe" --version | grep -q "handprobe $version"
"$root/usr/bin/handprobe" project create "$scratch/p.handprobe" --quiet
"$root/usr/bin/handprobe" project info "$scratch/p.handprobe" --json | grep -q '"schema_version"'
echo "installed package runs"
