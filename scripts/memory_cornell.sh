#!/usr/bin/env bash
# Peak memory of the same render in mcint and Mitsuba 3, side by side and alternating: the
# Cornell box at SIZE² (default 1024), SPP samples per pixel (default 16), 7 bounces (Mitsuba's
# max_depth = 8), no Russian roulette, one render each, ROUNDS rounds (default 3). Prints the
# maximum resident set size of each process (GNU time's "Maximum resident set size").
#
#   cargo build --release
#   pip install mitsuba numpy; apt-get install libllvm19   # for Mitsuba's LLVM variant
#   scripts/memory_cornell.sh [SIZE] [SPP] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-1024}
spp=${2:-16}
rounds=${3:-3}
export DRJIT_LIBLLVM_PATH=${DRJIT_LIBLLVM_PATH:-/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1}
out=$(mktemp -d)
peak() { /usr/bin/time -v "$@" 2>&1 >/dev/null | awk -F': ' '/Maximum resident/ {printf "%.1f MiB\n", $2 / 1024}'; }
for round in $(seq "$rounds"); do
    echo "round $round: mcint          $(peak target/release/mcint render --scene cornell --width "$size" --height "$size" --spp "$spp" --max-depth 7 --out "$out/c.png" --quiet)"
    echo "round $round: mitsuba (llvm) $(peak python3 scripts/mitsuba_cornell.py --size "$size" --spp "$spp" --renders 1 --rr-depth 100 llvm_ad_rgb)"
done
rm -rf "$out"
