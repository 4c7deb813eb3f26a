#!/bin/sh
# Regions kept apart (simplify/README.md) on a Gmsh mesh of three regions: bench/blade_regions.geo
# at lc 0.03 (the blade with its holes filled as two plugs). `ptet simplify --ratio 0.1` with the
# regions (the default, gmsh:physical) and with `--regions none`, taking turns, whole commands by
# the wall clock and peak resident set; each result checked by bench/check_regions.py and by
# `ptet stats` (the volume in another region, quality/compare.h). Then the
# archive (`--ratio 0.03`), `ptet verify --against` the input, and its 3 % and 30 % levels checked.
# Outputs: OUT/regions.txt, OUT/machine.txt; the meshes and the archive go to a scratch folder,
# removed at the end.
#
# usage: bench/run_regions.sh OUT PTET [ROUNDS]    (default rounds: 3)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: bench/run_regions.sh OUT PTET [ROUNDS]"
out=${1:?$usage}
ptet=${2:?$usage}
rounds=${3:-3}
. "$here/machine_txt.sh"
begin_scratch_run "$out"
input=$work/blade_regions.msh
gmsh -3 "$here/blade_regions.geo" -setnumber lc 0.03 -o "$input" > "$work/gmsh.log" 2>&1
{
    "$ptet" info "$input"
    simplify_in_turns "$ptet" "$input" "$work/level" vtu "$rounds" regions auto none
    for regions in auto none; do
        /usr/bin/python3 "$here/check_regions.py" "$work/level_$regions.vtu" "$ptet"
        "$ptet" stats "$input" "$work/level_$regions.vtu" | grep -E "^(regions|outside|volume ratio)"
    done
    /usr/bin/time -f "archive: %e s, %M KB" "$ptet" simplify "$input" --ratio 0.03 -o "$work/regions.ptet.h5" -q 2>&1
    echo "archive bytes: $(wc -c < "$work/regions.ptet.h5")"
    "$ptet" verify "$work/regions.ptet.h5" --against "$input"
    for ratio in 0.03 0.3; do
        "$ptet" extract "$work/regions.ptet.h5" --ratio "$ratio" -o "$work/archive_$ratio.vtu" -q
        /usr/bin/python3 "$here/check_regions.py" "$work/archive_$ratio.vtu" "$ptet"
        "$ptet" stats "$input" "$work/archive_$ratio.vtu" | grep -E "^regions"
    done
} | tee "$out/regions.txt"
