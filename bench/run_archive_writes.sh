#!/bin/sh
# Two ptet builds writing the same archives, taking turns: the wall clock and peak resident set
# of the whole `ptet simplify IN -o OUT.ptet.h5` (read, simplify, build the hierarchy, write),
# default and --fast-levels, and whether the two builds wrote the same bytes.
# Outputs: OUT/writes.txt (one line a run: mesh, options, build, seconds, KB), OUT/machine.txt.
#
# usage: bench/run_archive_writes.sh OUT OLD_PTET NEW_PTET [ROUNDS]    (default rounds: 3)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: bench/run_archive_writes.sh OUT OLD_PTET NEW_PTET [ROUNDS]"
out=${1:?$usage}
old=${2:?$usage}
new=${3:?$usage}
rounds=${4:-3}
mkdir -p "$out"
. "$here/machine_txt.sh"
write_machine_txt "$out/machine.txt"
: > "$out/writes.txt"
for name in blade_100k combustor blade_1m; do
    input=$here/inputs/$name.vtu
    if [ ! -s "$input" ]; then
        echo "skipped $name: $input missing (bench/make_inputs.sh)"
        continue
    fi
    case $name in
        blade_1m) ratio=0.03 ;;
        *) ratio=0.1 ;;
    esac
    for options in "" "--fast-levels"; do
        round=0
        while [ "$round" -lt "$rounds" ]; do
            for build in old new; do
                if [ "$build" = old ]; then ptet=$old; else ptet=$new; fi
                /usr/bin/time -f "$name ${options:-default} $build %e s %M KB" -a -o "$out/writes.txt" \
                    "$ptet" simplify "$input" --ratio "$ratio" $options -o "$out/$build.ptet.h5" -q
            done
            round=$((round + 1))
        done
        if cmp -s "$out/old.ptet.h5" "$out/new.ptet.h5"; then same="the same bytes"; else same="DIFFERENT bytes"; fi
        echo "$name ${options:-default}: $same" | tee -a "$out/writes.txt"
        rm -f "$out/old.ptet.h5" "$out/new.ptet.h5"
    done
done
