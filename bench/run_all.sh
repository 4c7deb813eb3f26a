#!/bin/sh
# Runs ptet_bench on every input that bench/make_inputs.sh generated, one after the other.
# Outputs: bench/results/NAME.{txt,json,csv,svg} and NAME_levels.csv (gitignored); the plots are
# copied to bench/plots/ for RESULTS.md.
#
# usage: bench/run_all.sh [BUILD_DIR] [NAME...]     (default: build, every input present)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
[ $# -gt 0 ] && shift
names=${*:-blade_100k blade_1m combustor blade_3m}
mkdir -p "$here/results" "$here/plots"
. "$here/machine_txt.sh"
write_machine_txt "$here/results/machine.txt"
for name in $names; do
    input=$here/inputs/$name.vtu
    if [ ! -s "$input" ]; then
        echo "skipped $name: $input missing (bench/make_inputs.sh)"
        continue
    fi
    # The 3M-tet mesh: one reduction and single repetitions, to keep the run within minutes.
    case $name in
        blade_3m) extra=${BENCH_ARGS_3M:---reductions 0.9 --repeat 1 --curve 0} ;;
        *) extra=${BENCH_ARGS:-} ;;
    esac
    echo "== $name $extra"
    # shellcheck disable=SC2086
    "$build/bench/ptet_bench" "$input" --out "$here/results/$name" $extra > "$here/results/$name.txt" \
        2> "$here/results/$name.log" ||
        echo "ptet_bench failed on $name (see results/$name.log)"
    cat "$here/results/$name.txt"
    [ -s "$here/results/$name.svg" ] && cp "$here/results/$name.svg" "$here/plots/$name.svg"
done
