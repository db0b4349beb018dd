"""Option prices to an absolute tolerance, by mcint and by QMCPy 2.4, side by side.

Two cases with QMCPy's `FinancialOption` defaults (S0 = 30, K = 35, sigma = 0.5, r = 0, T = 1,
the path by PCA) on Sobol points with the digital-net rule (QMCPy `CubQMCNetG` on
`DigitalNetB2`, mcint's default `net` criterion for `sobol`), to ±1e-3:

* the arithmetic Asian call (trapezoidal rule) on d = 64 monitoring times (about 1.7852);
* the European call on d = 16 monitoring times (Black–Scholes 4.2114529762).

Each round runs the same SEEDS seeds (default 5) of each case in each tool, alternating tool
by tool, and prints one JSON line per round and case: the points every run used, the largest
distance from the reference value, and the fastest and median time of each tool. Times are
in-process: QMCPy's `integrate()` call, mcint's `elapsed_s` (the whole command, the PCA and
the sampler set-up included, process start excluded), mcint on all cores; QMCPy is vectorized
numpy on one. A warm-up call of each tool comes first. Take timings only on a quiet machine.

    cargo build --release
    python3 -m venv target/venv-qmcpy && target/venv-qmcpy/bin/pip install qmcpy
    target/venv-qmcpy/bin/python scripts/qmcpy_options_side_by_side.py [ROUNDS] [SEEDS]
"""

import json
import statistics
import subprocess
import sys
import time

import qmcpy as qp

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 5
mcint = "target/release/mcint"

# (name, d, mcint --function, QMCPy option, reference value)
cases = [
    ("arithmetic Asian call", 64, "asian", "ASIAN", 1.7852),
    ("European call", 16, "european", "EUROPEAN", 4.211452976234058),
]


def ours(function, d, seed):
    out = subprocess.run(
        [mcint, "integrate", "--function", function, "--dim", str(d), "--decomp-type", "pca",
         "--abs-tol", "1e-3", "--seed", str(seed), "--json"],
        capture_output=True, text=True, check=True,
    )
    r = json.loads(out.stdout)
    return r["elapsed_s"], r["samples_used"], r["estimate"]


def theirs(option, d, seed):
    integrand = qp.FinancialOption(qp.DigitalNetB2(d, seed=seed), option=option, decomp_type="PCA")
    t = time.perf_counter()
    sol, data = qp.CubQMCNetG(integrand, abs_tol=1e-3).integrate()
    return time.perf_counter() - t, int(data.n_total), float(sol)


for _, d, function, option, _ in cases:
    ours(function, d, 0)
    theirs(option, d, 0)
for r in range(rounds):
    for name, d, function, option, reference in cases:
        runs = {"mcint": [], "qmcpy": []}
        for seed in range(1, seeds + 1):
            runs["mcint"].append(ours(function, d, seed))
            runs["qmcpy"].append(theirs(option, d, seed))
        line = {"round": r + 1, "case": f"{name}, d = {d}, to ±1e-3"}
        for tool, rs in runs.items():
            times = [t for t, _, _ in rs]
            line[tool] = {
                "points": [n for _, n, _ in rs],
                "max_abs_error": max(abs(v - reference) for _, _, v in rs),
                "fastest_ms": round(1e3 * min(times), 3),
                "median_ms": round(1e3 * statistics.median(times), 3),
            }
        print(json.dumps(line), flush=True)
