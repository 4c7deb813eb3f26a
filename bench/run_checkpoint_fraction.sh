#!/bin/sh
# Where the default archive's checkpoint goes: the default (one at about a fifth of the input)
# against --checkpoints 0.1 (the default before), on the 97k and 1.18M blades and the combustor.
# Each: ptet_bench on the 97 % hierarchy, VTK's decimator not run, levels on both sides of each
# checkpoint, ptet's and VTK's reads of a level taking turns. Outputs OUT/NAME_cpF.{txt,log,json,
# csv} and NAME_cpF_levels.csv, OUT/machine.txt, OUT/sizes.txt (archive bytes, VTU bytes).
#
# usage: bench/run_checkpoint_fraction.sh OUT [BUILD_DIR] [REPEAT]   (defaults: build, 5)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: bench/run_checkpoint_fraction.sh OUT [BUILD_DIR] [REPEAT]}
build=${2:-$here/../build}
repeat=${3:-5}
mkdir -p "$out"
. "$here/machine_txt.sh"
write_machine_txt "$out/machine.txt"
: > "$out/sizes.txt"
for name in blade_100k combustor blade_1m; do
    input=$here/inputs/$name.vtu
    if [ ! -s "$input" ]; then
        echo "skipped $name: $input missing (bench/make_inputs.sh)"
        continue
    fi
    for fraction in default 0.1; do
        tag=${name}_cp$fraction
        set -- --reductions 0.97 --skip-vtk --curve 0 --levels 0.03,0.1,0.15,0.2,0.21,0.25,0.3,1 --repeat "$repeat" \
            --out "$out/$tag" --work "$out/work_$tag"
        if [ "$fraction" != default ]; then set -- "$@" --checkpoints "$fraction"; fi
        echo "== $tag"
        "$build/bench/ptet_bench" "$input" "$@" > "$out/$tag.txt" 2> "$out/$tag.log" || echo "ptet_bench failed on $tag (see $tag.log)"
        echo "$tag archive $(stat -c %s "$out/work_$tag/$name.ptet.h5") vtu $(stat -c %s "$out/work_$tag/$name.zlib.vtu")" >> "$out/sizes.txt"
        rm -rf "$out/work_$tag"
        cat "$out/$tag.txt"
    done
done
cat "$out/sizes.txt"
