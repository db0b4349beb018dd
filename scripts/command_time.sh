#!/usr/bin/env bash
# Whole-command wall time (start-up, work and exit) of one or more mcint binaries on the same
# arguments, alternating the binaries run by run, with /bin/true beside them as the floor this
# machine puts under any process. Prints each one's median and range over the runs, in ms, and
# each binary's median over the first one's.
#
#   scripts/command_time.sh [RUNS] BINARY [BINARY ...] -- ARGS...
#   scripts/command_time.sh 50 target/release/mcint -- integrate --function keister --dim 3 --abs-tol 1e-3
#
# RUNS defaults to 50. Times come from bash's $EPOCHREALTIME (no process is started to read
# the clock); output goes to /dev/null.
set -euo pipefail

runs=50
if [[ ${1:-} =~ ^[0-9]+$ ]]; then
    runs=$1
    shift
fi
binaries=()
while [[ $# -gt 0 && $1 != "--" ]]; do
    binaries+=("$1")
    shift
done
[[ ${1:-} == "--" && ${#binaries[@]} -gt 0 ]] || {
    echo "usage: $0 [RUNS] BINARY [BINARY ...] -- ARGS..." >&2
    exit 2
}
shift
binaries+=(/bin/true)

declare -A times
for b in "${binaries[@]}"; do
    "$b" "$@" >/dev/null 2>&1 || true # warm the page cache
    times[$b]=""
done
for ((r = 0; r < runs; r++)); do
    for b in "${binaries[@]}"; do
        t0=$EPOCHREALTIME
        "$b" "$@" >/dev/null 2>&1 || true
        t1=$EPOCHREALTIME
        times[$b]+="$((10#${t1/./} - 10#${t0/./})) "
    done
done

median() { tr ' ' '\n' | grep . | sort -n | awk '{v[NR]=$1} END {m = (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2; printf "%.3f %.3f %.3f\n", m/1000, v[1]/1000, v[NR]/1000}'; }

first=""
for b in "${binaries[@]}"; do
    read -r m lo hi < <(echo "${times[$b]}" | median)
    [[ -n $first ]] || first=$m
    printf "%-40s median %7.3f ms  (range %.3f-%.3f)  / first %.2f\n" "$b" "$m" "$lo" "$hi" "$(awk -v a="$m" -v f="$first" 'BEGIN{print a/f}')"
done
