#!/bin/sh
# Boundary patches (simplify/README.md, "Boundary patches") on a Gmsh mesh with six named surface
# groups: bench/blade_patches.geo at lc 0.03 (the blade, its top face in two patches that meet on
# a flat face). `ptet simplify --ratio 0.1 -o LEVEL.msh` with the borders kept (the default) and
# with `--patches none`, taking turns, whole commands by the wall clock and peak resident set; each
# level checked by bench/check_patches.py and measured by `ptet stats` (hausdorff and
# patch_hausdorff). Then archives (`--ratio 0.03`) of the mesh, of the mesh with `--patches none`
# and of its VTU (no triangles: the same hierarchy as `none`, which the
# script checks): their sizes, `ptet verify --against` and the time `ptet verify` takes, levels
# extracted to .msh and checked, and extraction by ptet_extract_timer of `none` and the VTU's
# archive taking turns (what the triangles cost a reader).
# Outputs: OUT/patches.txt, OUT/machine.txt; the meshes and archives go to a scratch folder,
# removed at the end.
#
# usage: bench/run_patches.sh OUT BUILD [ROUNDS]    (BUILD: the build folder; default rounds: 3)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: bench/run_patches.sh OUT BUILD [ROUNDS]"
out=${1:?$usage}
build=${2:?$usage}
rounds=${3:-3}
ptet=$build/tools/ptet
timer=$build/bench/ptet_extract_timer
. "$here/machine_txt.sh"
begin_scratch_run "$out"
input=$work/blade_patches.msh
gmsh -3 "$here/blade_patches.geo" -setnumber lc 0.03 -o "$input" > "$work/gmsh.log" 2>&1
"$ptet" convert "$input" "$work/blade_patches.vtu" 2> "$work/convert.log"
{
    "$ptet" info "$input"
    simplify_in_turns "$ptet" "$input" "$work/level" msh "$rounds" patches keep none
    for patches in keep none; do
        /usr/bin/python3 "$here/check_patches.py" "$work/level_$patches.msh"
        echo "ptet stats, patches $patches:"
        "$ptet" stats "$input" "$work/level_$patches.msh" | grep -E "^(hausdorff|patches)"
    done
    /usr/bin/time -f "archive keep: %e s, %M KB" "$ptet" simplify "$input" --ratio 0.03 -o "$work/keep.ptet.h5" -q 2>&1
    /usr/bin/time -f "archive none: %e s, %M KB" "$ptet" simplify "$input" --ratio 0.03 --patches none -o "$work/none.ptet.h5" -q 2>&1
    /usr/bin/time -f "archive of the VTU: %e s, %M KB" "$ptet" simplify "$work/blade_patches.vtu" --ratio 0.03 -o "$work/vtu.ptet.h5" -q 2>&1
    for a in keep none vtu; do echo "archive $a: $(wc -c < "$work/$a.ptet.h5") bytes"; done
    # The same hierarchy with and without the triangles: a level of each, as VTU (no triangles), the same bytes.
    "$ptet" extract "$work/none.ptet.h5" --ratio 0.3 -o "$work/none30.vtu" -q 2> /dev/null
    "$ptet" extract "$work/vtu.ptet.h5" --ratio 0.3 -o "$work/vtu30.vtu" -q 2> /dev/null
    cmp "$work/none30.vtu" "$work/vtu30.vtu" && echo "none and vtu archives: the same 30 % level"
    "$ptet" verify "$work/keep.ptet.h5" --against "$input" | tail -1
    for a in keep vtu; do
        for i in 1 2 3; do /usr/bin/time -f "verify $a: %e s, %M KB" "$ptet" verify "$work/$a.ptet.h5" > /dev/null 2>> "$work/verify.txt"; done
    done
    cat "$work/verify.txt"
    "$ptet" extract "$work/keep.ptet.h5" --ratio 0.03,0.3,1 -o "$work/lod-{}.msh" -q
    for f in "$work"/lod-*.msh; do /usr/bin/python3 "$here/check_patches.py" "$f"; done
    tets=$("$ptet" info "$input" | sed -n 's/^tets: //p')
    levels="$((tets * 3 / 100)) $((tets / 10)) $((tets / 5)) $((tets * 3 / 10)) $tets"
    round=0
    while [ "$round" -lt "$rounds" ]; do
        for a in none vtu; do
            echo "extraction, archive $a:"
            # shellcheck disable=SC2086
            "$timer" "$work/$a.ptet.h5" $levels --repeat 5
        done
        round=$((round + 1))
    done
} > "$out/patches.txt" 2>&1
sed "s|$work/||g" "$out/patches.txt" > "$out/patches.tmp" && mv "$out/patches.tmp" "$out/patches.txt"
cat "$out/patches.txt"
