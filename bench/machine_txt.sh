# Sourced by the bench run scripts: write_machine_txt FILE writes the machine and the commit a run
# was made on (the commit from the checkout beside this script, else $PTET_COMMIT; and
# $PTET_BUILD_COMMIT, if set, for a build of another commit that the run timed);
# begin_scratch_run does that and makes a scratch folder; simplify_in_turns times the choices of
# one simplify option against each other.
write_machine_txt() {
    {
        echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
        echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores"
        echo "memory: $(free -g | awk '/Mem:/ {print $2}') GB"
        echo "commit: $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo "${PTET_COMMIT:-unknown}")"
        if [ -n "${PTET_BUILD_COMMIT:-}" ]; then echo "build timed: $PTET_BUILD_COMMIT"; fi
    } > "$1"
}

# begin_scratch_run OUT: OUT made and OUT/machine.txt written; $work, a scratch folder removed
# when the script exits.
begin_scratch_run() {
    mkdir -p "$1"
    write_machine_txt "$1/machine.txt"
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
}

# simplify_in_turns PTET INPUT PREFIX EXT ROUNDS OPTION VALUE...: ROUNDS times, for each VALUE in
# turn, `PTET simplify INPUT --ratio 0.1 --OPTION VALUE -o PREFIX_VALUE.EXT -q`, by the wall clock
# and peak resident set ("OPTION VALUE: S s, K KB" a run, on stdout).
simplify_in_turns() {
    ptet_=$1 input_=$2 prefix_=$3 ext_=$4 rounds_=$5 option_=$6
    shift 6
    round_=0
    while [ "$round_" -lt "$rounds_" ]; do
        for value_ in "$@"; do
            /usr/bin/time -f "$option_ $value_: %e s, %M KB" "$ptet_" simplify "$input_" --ratio 0.1 --"$option_" "$value_" \
                -o "${prefix_}_$value_.$ext_" -q 2>&1
        done
        round_=$((round_ + 1))
    done
}
