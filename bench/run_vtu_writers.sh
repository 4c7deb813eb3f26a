#!/bin/sh
# ptet's VTU writer against VTK's on every input: file size and write time, the two writers
# taking turns on the same loaded mesh (ptet_bench --skip-vtk --skip-ptet: no simplification).
# Outputs: OUT/vtu_NAME.{txt,log,json,csv}, OUT/machine.txt.
#
# usage: bench/run_vtu_writers.sh OUT [BUILD_DIR]      (default build dir: build)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: bench/run_vtu_writers.sh OUT [BUILD_DIR]}
build=${2:-$here/../build}
mkdir -p "$out"
. "$here/machine_txt.sh"
write_machine_txt "$out/machine.txt"
for name in blade_100k combustor blade_1m blade_3m; do
    input=$here/inputs/$name.vtu
    if [ ! -s "$input" ]; then
        echo "skipped $name: $input missing (bench/make_inputs.sh)"
        continue
    fi
    case $name in
        blade_3m) repeat=3 ;;
        *) repeat=5 ;;
    esac
    "$build/bench/ptet_bench" "$input" --skip-vtk --skip-ptet --curve 0 --reductions 0.9 --repeat "$repeat" \
        --out "$out/vtu_$name" --work "$out/work_$name" > "$out/vtu_$name.txt" 2> "$out/vtu_$name.log" ||
        echo "ptet_bench failed on $name (see vtu_$name.log)"
    rm -rf "$out/work_$name" "$out/vtu_$name.svg"
    grep -A1 "VTK zlib VTU" "$out/vtu_$name.txt" || true
done
