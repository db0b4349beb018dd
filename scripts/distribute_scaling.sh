#!/usr/bin/env bash
# 1 against 2 processes, each with one thread, on a CPU-bound integration and a render: as 2
# shards run at once (then merged) and as 2 MPI ranks, against one process. Alternating rounds;
# prints each round's seconds and the median speed-ups (for ranks also less mpirun's own start,
# timed as 2 ranks of a run of no work). Needs a build with `--features mpi`.
# Usage: scripts/distribute_scaling.sh [path/to/mcint] [rounds]
set -euo pipefail
cd "$(dirname "$0")/.."
mcint=${1:-target/release/mcint}
rounds=${2:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
integrate=(integrate --function keister --dim 8 --samples 2097152 --replicates 8)
render=(render --scene cornell --width 128 --height 128 --spp 128 --out "$work/r.pfm")
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }
shards() { # two shards at once, then the merge
    rm -f "$work"/s*.json
    "$mcint" --quiet --threads 1 "$@" --shard 1/2 --state-out "$work/s1.json" > /dev/null &
    "$mcint" --quiet --threads 1 "$@" --shard 2/2 --state-out "$work/s2.json" > /dev/null
    wait
    "$mcint" --quiet merge "$work/s1.json" "$work/s2.json" --json > /dev/null
}
declare -A t
for name in integrate render; do
    declare -n cmd=$name
    for r in $(seq 1 "$rounds"); do
        t[$name,one,$r]=$(seconds "$mcint" --quiet --threads 1 "${cmd[@]}" --json)
        t[$name,shards,$r]=$(seconds shards "${cmd[@]}")
        t[$name,ranks,$r]=$(seconds mpirun -np 2 "$mcint" --quiet --threads 1 "${cmd[@]}" --json)
        # mpirun's own start and end: 2 ranks of a run of no work.
        launch=$(seconds mpirun -np 2 "$mcint" --quiet --threads 1 integrate --function gaussian --samples 1024 --json)
        t[$name,ranks-less-launch,$r]=$(echo "${t[$name,ranks,$r]} - $launch" | bc -l)
        echo "$name round $r: one ${t[$name,one,$r]} s, 2 shards ${t[$name,shards,$r]} s, 2 ranks ${t[$name,ranks,$r]} s (mpirun alone $launch s)"
    done
    for way in shards ranks ranks-less-launch; do
        ratios=$(for r in $(seq 1 "$rounds"); do echo "${t[$name,one,$r]} / ${t[$name,$way,$r]}" | bc -l; done | sort -g)
        median=$(echo "$ratios" | sed -n "$(( (rounds + 1) / 2 ))p")
        printf '%s, 2 %s: median speed-up %.2f (range %.2f–%.2f)\n' "$name" "$way" "$median" \
            "$(echo "$ratios" | head -1)" "$(echo "$ratios" | tail -1)"
    done
done
