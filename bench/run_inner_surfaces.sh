#!/bin/sh
# Tagged surfaces inside the domain (simplify/README.md, "Boundary patches"), each meshed by Gmsh
# at lc LC (default 0.012: 2.6 to 2.7M tets), its surface physical surface 12:
# - shell: tests/data/gmsh/inner_shell.geo, the unit box around an inner box in one physical
#   volume: the inner box's faces cut the domain in two (an interface);
# - plate: tests/data/gmsh/baffle.geo, a plate embedded in the unit box (a baffle).
# For each: `ptet simplify --ratio 0.1 -o LEVEL.msh` with the patches kept (the default) and with
# `--patches none`, taking turns, whole commands by the wall clock and peak resident set; then as
# far as it goes (`--ratio 0.001`) and `ptet check` of that level; then an archive (`--ratio
# 0.01`), `ptet verify --against`, and its 1 %, 10 %, 30 % and finest levels. Every level checked
# by bench/check_inner_surfaces.py (the surface whole and in place, no tet across it).
# Outputs: OUT/inner_surfaces.txt, OUT/machine.txt; the meshes go to a scratch folder, removed at
# the end.
#
# usage: bench/run_inner_surfaces.sh OUT BUILD [ROUNDS] [LC]    (default rounds: 2)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: bench/run_inner_surfaces.sh OUT BUILD [ROUNDS] [LC]"
out=${1:?$usage}
build=${2:?$usage}
rounds=${3:-2}
lc=${4:-0.012}
ptet=$build/tools/ptet
check="/usr/bin/python3 $here/check_inner_surfaces.py"
. "$here/machine_txt.sh"
begin_scratch_run "$out"
{
    for case in shell:inner_shell plate:baffle; do
        kind=${case%%:*}
        geo=${case#*:}
        dir=$work/$kind
        mkdir -p "$dir"
        input=$dir/$geo.msh
        echo "== $kind ($geo.geo, lc $lc)"
        gmsh -3 "$here/../tests/data/gmsh/$geo.geo" -setnumber lc "$lc" -format msh41 -bin -o "$input" > "$dir/gmsh.log" 2>&1
        "$ptet" info "$input"
        simplify_in_turns "$ptet" "$input" "$dir/level" msh "$rounds" patches keep none
        $check "$kind" "$dir/level_keep.msh" "$dir/level_none.msh"
        /usr/bin/time -f "as far as it goes: %e s, %M KB" "$ptet" simplify "$input" --ratio 0.001 -o "$dir/far.msh" 2>&1
        $check "$kind" "$dir/far.msh"
        "$ptet" check "$dir/far.msh" | tail -1
        /usr/bin/time -f "archive: %e s, %M KB" "$ptet" simplify "$input" --ratio 0.01 -o "$dir/$kind.ptet.h5" -q 2>&1
        echo "archive: $(wc -c < "$dir/$kind.ptet.h5") bytes"
        "$ptet" verify "$dir/$kind.ptet.h5" --against "$input" | tail -1
        "$ptet" extract "$dir/$kind.ptet.h5" --ratio 0.01,0.1,0.3,1 -o "$dir/lod-{}.msh" -q
        $check "$kind" "$dir"/lod-*.msh
    done
} > "$out/inner_surfaces.txt" 2>&1
sed "s|$work/||g" "$out/inner_surfaces.txt" | grep -v '^$' > "$out/inner_surfaces.tmp" && mv "$out/inner_surfaces.tmp" "$out/inner_surfaces.txt"
cat "$out/inner_surfaces.txt"
