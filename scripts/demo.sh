#!/usr/bin/env bash
# Sets up, builds, and runs ptet's main job on the bundled example mesh (examples/post.vtu,
# VTK's CFD "post" data set: 8,750 tets with a Pressure field): simplify it into a progressive
# archive, look inside, pull a level out, measure it, verify the archive, convert the level,
# and pull a series of levels in one pass. Then a mesh of two materials (Gmsh's physical groups
# 7 "solid" and 9 "fluid", tests/data/gmsh/two_regions.msh): its coarsest level mixes none of
# their volume, and keeps their names.
# Everything it writes goes to demo-output/.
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
$ptet simplify examples/post.vtu -o "$out/post.ptet.h5" --stats
$ptet info "$out/post.ptet.h5" --plot "$out/post-errors.svg"
$ptet extract "$out/post.ptet.h5" -o "$out/post-quarter.vtu" --ratio 0.25
$ptet stats examples/post.vtu "$out/post-quarter.vtu"
$ptet verify "$out/post.ptet.h5" --against examples/post.vtu
$ptet convert "$out/post-quarter.vtu" "$out/post-quarter.ele"
$ptet convert "$out/post-quarter.vtu" "$out/post-quarter.off" --field Pressure
$ptet convert "$out/post-quarter.vtu" "$out/post-quarter.vtk"
$ptet convert "$out/post-quarter.vtu" "$out/post-quarter.mesh"   # + post-quarter.sol, for MMG
$ptet extract "$out/post.ptet.h5" -o "$out/post-lod-{}.vtu" --ratio 0.05,0.25,1
$ptet info tests/data/gmsh/two_regions.msh
$ptet simplify tests/data/gmsh/two_regions.msh -o "$out/two_regions.ptet.h5"
$ptet extract "$out/two_regions.ptet.h5" -o "$out/two_regions-base.msh" --level 0
$ptet stats tests/data/gmsh/two_regions.msh "$out/two_regions-base.msh"
$ptet info "$out/two_regions-base.msh"
