#!/bin/sh
# The archive runs of RESULTS.md: archive sizes and extraction times of every input, VTK's
# decimator not run (the simplification figures come from run_all.sh). Three kinds of archive:
#   NAME            the default archive (format 5.1) of the 97 % hierarchy (the 3M blade: 90 %);
#   NAME_fast       the --fast-levels archive (format 6.0), seven levels from 3 % to the input;
#   combustor_fast_cp02  the combustor's --fast-levels archive with one checkpoint at 20 %.
# Outputs: OUT/NAME.{txt,log,json,csv} and NAME_levels.csv, OUT/machine.txt, OUT/times.txt.
#
# usage: bench/run_archives.sh OUT [BUILD_DIR]      (default build dir: build)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: bench/run_archives.sh OUT [BUILD_DIR]}
build=${2:-$here/../build}
mkdir -p "$out"
. "$here/machine_txt.sh"
write_machine_txt "$out/machine.txt"
run() {  # run TAG NAME ARGS...
    tag=$1 name=$2
    shift 2
    input=$here/inputs/$name.vtu
    if [ ! -s "$input" ]; then
        echo "skipped $tag: $input missing (bench/make_inputs.sh)"
        return 0
    fi
    echo "== $tag $*"
    "$build/bench/ptet_bench" "$input" --skip-vtk --curve 0 --out "$out/$tag" --work "$out/work_$tag" "$@" \
        > "$out/$tag.txt" 2> "$out/$tag.log" || echo "ptet_bench failed on $tag (see $tag.log)"
    rm -rf "$out/work_$tag"
    cat "$out/$tag.txt"
}
echo "start $(date -u +%H:%M:%S)" > "$out/times.txt"
for name in blade_100k combustor blade_1m blade_3m; do
    case $name in
        blade_3m) run "$name" "$name" --reductions 0.9 --repeat 1 ;;
        *) run "$name" "$name" --reductions 0.97 --repeat 3 ;;
    esac
done
echo "default done $(date -u +%H:%M:%S)" >> "$out/times.txt"
levels=0.03,0.1,0.2,0.3,0.5,0.8,1
for name in blade_100k combustor blade_1m blade_3m; do
    case $name in
        blade_3m) repeat=3 ;;
        *) repeat=5 ;;
    esac
    run "${name}_fast" "$name" --fast-levels --reductions 0.97 --levels "$levels" --repeat "$repeat"
done
echo "fast done $(date -u +%H:%M:%S)" >> "$out/times.txt"
run combustor_fast_cp02 combustor --fast-levels --checkpoints 0.2 --reductions 0.97 \
    --levels 0.03,0.1,0.15,0.2,0.21,0.22,0.24,0.3,0.4,0.5,0.8,1 --repeat 11
echo "end $(date -u +%H:%M:%S)" >> "$out/times.txt"
