#!/usr/bin/env bash
# Sets up, builds, and runs ptet's main job on the bundled example mesh (examples/post.vtu,
# a VTK CFD data set with a Pressure field). Output goes to demo-output/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh build
ptet=build/tools/ptet
out=demo-output
rm -rf "$out" && mkdir -p "$out"

set -x
$ptet info examples/post.vtu
$ptet check examples/post.vtu
$ptet convert examples/post.vtu "$out/post.ele"
$ptet convert examples/post.vtu "$out/post.off" --field Pressure
