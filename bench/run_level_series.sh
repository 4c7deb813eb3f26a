#!/bin/sh
# A series of levels from one archive: one `ptet extract` a level against one `ptet extract` of
# them all (`--ratio R1,R2,... -o OUT/lod-{}.vtu`), taking turns, whole commands by the wall
# clock and peak resident set; and whether both wrote the same files.
# The archives: the 1.18M blade's default and --fast-levels ones (`ptet simplify --ratio 0.03`),
# each with the series up to the input and the series without it.
# Outputs: OUT/series.txt (one line a run: archive, series, how, seconds, KB), OUT/machine.txt.
#
# usage: bench/run_level_series.sh OUT PTET [ROUNDS]    (default rounds: 3)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
usage="usage: bench/run_level_series.sh OUT PTET [ROUNDS]"
out=${1:?$usage}
ptet=${2:?$usage}
rounds=${3:-3}
input=$here/inputs/blade_1m.vtu
if [ ! -s "$input" ]; then
    echo "$input missing (bench/make_inputs.sh 1m)"
    exit 1
fi
mkdir -p "$out"
. "$here/machine_txt.sh"
write_machine_txt "$out/machine.txt"
: > "$out/series.txt"
"$ptet" simplify "$input" --ratio 0.03 -o "$out/default.ptet.h5" -q
"$ptet" simplify "$input" --ratio 0.03 --fast-levels -o "$out/fast.ptet.h5" -q
for archive in default fast; do
    for series in 0.03,0.1,0.3,0.6,1 0.2,0.4,0.6,0.8; do
        round=0
        while [ "$round" -lt "$rounds" ]; do
            rm -rf "$out/apart" "$out/together"
            mkdir "$out/apart" "$out/together"
            # One command a level: the time of all of them, the largest peak.
            start=$(date +%s.%N)
            peak=0
            for r in $(echo "$series" | tr ',' ' '); do
                /usr/bin/time -f "%M" -o "$out/rss.txt" "$ptet" extract "$out/$archive.ptet.h5" --ratio "$r" \
                    -o "$out/apart/lod-{}.vtu" -q
                kb=$(cat "$out/rss.txt")
                if [ "$kb" -gt "$peak" ]; then peak=$kb; fi
            done
            end=$(date +%s.%N)
            echo "$archive $series apart $(echo "$end - $start" | bc) s $peak KB" >> "$out/series.txt"
            /usr/bin/time -f "$archive $series together %e s %M KB" -a -o "$out/series.txt" \
                "$ptet" extract "$out/$archive.ptet.h5" --ratio "$series" -o "$out/together/lod-{}.vtu" -q
            round=$((round + 1))
        done
        if diff -r "$out/apart" "$out/together" > /dev/null; then same="the same files"; else same="DIFFERENT files"; fi
        echo "$archive $series: $same ($(ls "$out/together" | tr '\n' ' '))" | tee -a "$out/series.txt"
    done
done
rm -rf "$out/apart" "$out/together" "$out/rss.txt" "$out/default.ptet.h5" "$out/fast.ptet.h5"
