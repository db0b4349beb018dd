#!/usr/bin/env bash
# `mpirun -np 1|2|3 mcint …` prints the JSON (timings aside) and writes the image bytes of the
# same command run as one process, and a run checkpointed on 2 ranks resumes on 3 to the same
# result. Usage: scripts/mpi_check.sh [path/to/mcint built with --features mpi]
set -euo pipefail
cd "$(dirname "$0")/.."
mcint=${1:-target/release/mcint}
# Open MPI refuses root without these, and more ranks than cores without oversubscription
# (Open MPI 4: --oversubscribe; Open MPI 5: PRTE_MCA_rmaps_default_mapping_policy=:oversubscribe).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export PRTE_MCA_rmaps_default_mapping_policy=:oversubscribe
mpirun=(mpirun --oversubscribe)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
strip() {
    python3 -c '
import json, sys
v = json.load(sys.stdin)
for k in ("elapsed_s", "seconds", "rays_per_second"):
    v.pop(k, None)
print(json.dumps(v, sort_keys=True))'
}
failed=0
compare() { # name, image file or "", command...
    local name=$1 image=$2
    shift 2
    local expected bytes got
    expected=$("$mcint" --quiet "$@" --json | strip)
    [ -n "$image" ] && cp "$image" "$work/expected-image"
    for np in 1 2 3; do
        got=$("${mpirun[@]}" -np "$np" "$mcint" --quiet --threads 1 "$@" --json | strip)
        if [ "$got" != "$expected" ]; then
            echo "FAIL $name -np $np: $got"; failed=1
        elif [ -n "$image" ] && ! cmp -s "$image" "$work/expected-image"; then
            echo "FAIL $name -np $np: the image differs"; failed=1
        else
            echo "same $name -np $np"
        fi
    done
}
compare "integrate plain" "" integrate --function gaussian --dim 4 --samples 65536
compare "integrate net to 1e-5" "" integrate --function gaussian --dim 4 --abs-tol 1e-5
compare "integrate replicates to 1e-4" "" integrate --function oscillatory --dim 3 --abs-tol 1e-4 --criterion replicates
compare "pi" "" pi --samples 1000000
compare "converge" "" converge --problem pi --samplers uniform,sobol --max-samples 1024 --replicates 4 --out "$work/c.png"
compare "render" "$work/r.pfm" render --scene cornell --width 32 --height 24 --spp 8 --out "$work/r.pfm"
# A checkpointed run on 2 ranks (one record per rank) resumes on 3.
mkdir "$work/cp"
args=(integrate --function gaussian --dim 4 --samples 65536)
expected=$("$mcint" --quiet "${args[@]}" --json | strip)
"${mpirun[@]}" -np 2 "$mcint" --quiet "${args[@]}" --checkpoint "$work/cp" --json > /dev/null
got=$("${mpirun[@]}" -np 3 "$mcint" --quiet "${args[@]}" --resume "$work/cp" --json | strip)
if [ "$got" == "$expected" ] && [ -f "$work/cp/rank-1.json" ]; then
    echo "same resumed on 3 ranks from 2 ranks' checkpoint"
else
    echo "FAIL resume: $got"; failed=1
fi
# Ranks given different arguments refuse to start (naming the argument), and a rank that fails
# alone ends the job: neither hangs.
cat > "$work/differ.sh" <<WRAP
#!/usr/bin/env bash
if [ "\${OMPI_COMM_WORLD_RANK:-0}" = 1 ]; then exec "$mcint" "\${@/65536/32768}"; fi
exec "$mcint" "\$@"
WRAP
chmod +x "$work/differ.sh"
set +e
said=$(timeout 60 "${mpirun[@]}" -np 2 "$work/differ.sh" --quiet "${args[@]}" --json 2>&1)
status=$?
set -e
if [ $status -ne 0 ] && [ $status -ne 124 ] && grep -q "samples is 32768 there, 65536 on rank 0" <<< "$said"; then
    echo "refused ranks running different arguments (exit $status)"
else
    echo "FAIL ranks with different arguments: exit $status: $said"; failed=1
fi
exit $failed
