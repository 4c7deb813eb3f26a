#!/bin/sh
# Generates the benchmark inputs under bench/inputs/ (gitignored):
#   combustor.vtu     ../shared/data/combustor/combustor.vtu (215k tets, 5 CFD point fields), linked
#   blade_100k.vtu    Gmsh meshes of ../shared/bench/blade.geo, with the analytic point field
#   blade_1m.vtu        p = sin(3x) cos(2y) + tanh(10 (x - 2))
#   blade_3m.vtu      and every tet positively oriented (bench/msh_to_vtu.py, meshio).
# Sizes come from the geometry's characteristic length lc (tets grow as lc^-3), measured here
# with Gmsh 4.8.4: lc 0.07 -> 97,327 tets; lc 0.03 -> 1,177,778 tets (the 1.18M-tet mesh of the
# issues' reference figures); lc 0.022 -> 2,956,107 tets. Gmsh is slow on the large ones: 13 and
# 20 minutes of wall time here (1.6 GB peak for the largest) on a loaded machine.
#
# usage: bench/make_inputs.sh [100k] [1m] [3m]      (no argument: all of them)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
shared=$(cd "${PTET_SHARED:-$root/../shared}" && pwd)
out=$here/inputs
mkdir -p "$out"

ln -sf "$shared/data/combustor/combustor.vtu" "$out/combustor.vtu"
echo "$out/combustor.vtu -> $shared/data/combustor/combustor.vtu"

sizes=${*:-100k 1m 3m}
for size in $sizes; do
    case $size in
        100k) lc=0.07 ;;
        1m) lc=0.03 ;;
        3m) lc=0.022 ;;
        *) echo "unknown size '$size' (expected 100k, 1m or 3m)" >&2; exit 2 ;;
    esac
    if [ -s "$out/blade_$size.vtu" ]; then
        echo "$out/blade_$size.vtu exists, kept"
        continue
    fi
    echo "gmsh: blade.geo with lc $lc ..."
    gmsh -3 "$shared/bench/blade.geo" -setnumber lc "$lc" -format msh22 -o "$out/blade_$size.msh" \
        > "$out/blade_$size.gmsh.log" 2>&1
    /usr/bin/python3 "$here/msh_to_vtu.py" "$out/blade_$size.msh" "$out/blade_$size.vtu"
    rm -f "$out/blade_$size.msh"
done
