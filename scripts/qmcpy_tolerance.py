"""Keister's integrand in d = 3 to an absolute tolerance, by mcint and by QMCPy, side by side.

Two cases, as in QMCPy's own Keister example: Sobol points with the digital-net rule
(QMCPy `CubQMCNetG` on `DigitalNetB2`, mcint `--criterion net`) to ±1e-3, and iid points with
the CLT rule (QMCPy `CubMCCLT` on `IIDStdUniform`, mcint `--criterion clt`) to ±TOL_CLT
(default 1e-3; QMCPy then needs about 4.9e7 points and half a minute). Each round runs the
same SEEDS seeds (default 5) of each case in each tool, alternating tool by tool, and prints one
JSON line per round and case: the points every run used and the fastest and median time of
each tool. Times are in-process: QMCPy's `integrate()` call, mcint's `elapsed_s` (the whole
command, sampler set-up included, process start excluded), mcint on all cores (2 here); QMCPy
is vectorized numpy on one. A warm-up call of each tool comes first.

    cargo build --release
    pip install qmcpy
    python3 scripts/qmcpy_tolerance.py [ROUNDS] [SEEDS] [TOL_CLT]
"""

import json
import statistics
import subprocess
import sys
import time

import qmcpy as qp

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
tol_clt = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-3
mcint = "target/release/mcint"
exact = 2.168309102165474  # mcint's quadrature, which Keister (1996) prints as 2.1683

cases = [
    ("net", 1e-3, "sobol", lambda s: qp.CubQMCNetG(qp.Keister(qp.DigitalNetB2(3, seed=s)), abs_tol=1e-3)),
    ("clt", tol_clt, "uniform", lambda s: qp.CubMCCLT(qp.Keister(qp.IIDStdUniform(3, seed=s)), abs_tol=tol_clt)),
]


def ours(criterion, tol, sampler, seed):
    out = subprocess.run(
        [mcint, "integrate", "--function", "keister", "--dim", "3", "--sampler", sampler,
         "--criterion", criterion, "--abs-tol", str(tol), "--seed", str(seed), "--json"],
        capture_output=True, text=True, check=True,
    )
    r = json.loads(out.stdout)
    return r["elapsed_s"], r["samples_used"], r["estimate"]


def theirs(make, seed):
    t = time.perf_counter()
    sol, data = make(seed).integrate()
    return time.perf_counter() - t, int(data.n_total), float(sol)


for criterion, tol, sampler, make in cases:
    ours(criterion, tol, sampler, 0)
    theirs(make, 0)
for r in range(rounds):
    for criterion, tol, sampler, make in cases:
        runs = {"mcint": [], "qmcpy": []}
        for seed in range(1, seeds + 1):
            runs["mcint"].append(ours(criterion, tol, sampler, seed))
            runs["qmcpy"].append(theirs(make, seed))
        line = {"round": r + 1, "case": f"{criterion} to ±{tol:g}"}
        for tool, rs in runs.items():
            times = [t for t, _, _ in rs]
            line[tool] = {
                "points": [n for _, n, _ in rs],
                "max_abs_error": max(abs(v - exact) for _, _, v in rs),
                "fastest_ms": round(1e3 * min(times), 3),
                "median_ms": round(1e3 * statistics.median(times), 3),
            }
        print(json.dumps(line), flush=True)
