# Sourced by the bench run scripts: write_machine_txt FILE writes the machine and the commit a run
# was made on (the commit from the checkout beside this script, else $PTET_COMMIT).
write_machine_txt() {
    {
        echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
        echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores"
        echo "memory: $(free -g | awk '/Mem:/ {print $2}') GB"
        echo "commit: $(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo "${PTET_COMMIT:-unknown}")"
    } > "$1"
}
