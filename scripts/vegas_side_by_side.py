"""VEGAS+ by mcint and by vegas 6.4 (Lepage's Python package), side by side on the same
integrands with the same evaluations: 5 warm-up iterations (discarded) then 10 kept, each of
NEVAL evaluations (default 1e5), alpha 0.5, beta 0.75, at most 1000 increments per axis.

(a) the vegas tutorial's 4-D Gaussian exp(-100 Σ(x-½)²)·1013.2118364296088 on [-1,1]×[0,1]^3
    (mcint: the same integral in unit-cube coordinates, Genz gaussian a = 20,10,10,10,
    u = 0.75,0.5,0.5,0.5, times 2·1013.2118364296088 — VEGAS maps are affine-equivariant);
(b) the 8-D Gaussian peak Π (10/√π) exp(-100(xᵢ-½)²) (mcint: Genz gaussian a = 10, times
    (10/√π)^8);
(c) vegas's diagonal ridge in 4-D, with mcint's 100 Gaussians (vegas's docs use 1000; the
    ridge is the same smooth curve either way), also with beta = 0 (classic VEGAS).

Each round runs every case in each tool, alternating, and prints one JSON line per round and
case: the relative standard error (sdev/mean) and the time per evaluation of each tool. Times:
vegas's two integ() calls (numpy batch integrand, one core); mcint's elapsed_s (the whole
command but process start), on 1 thread and on all cores (2 here).

    cargo build --release
    pip install vegas==6.4.1
    python3 scripts/vegas_side_by_side.py [ROUNDS] [NEVAL]     (MCINT=path picks the binary)
"""

import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import vegas

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 2
neval = int(float(sys.argv[2])) if len(sys.argv) > 2 else 100_000
mcint = os.environ.get("MCINT", "target/release/mcint")
RIDGE_PEAKS = 100


@vegas.batchintegrand
def tutorial(x):
    return np.exp(-100.0 * np.sum((x - 0.5) ** 2, axis=1)) * 1013.2118364296088


@vegas.batchintegrand
def peak(x):
    return (10.0 / math.sqrt(math.pi)) ** 8 * np.exp(-100.0 * np.sum((x - 0.5) ** 2, axis=1))


@vegas.batchintegrand
def ridge(x):
    total = np.zeros(x.shape[0])
    for j in range(RIDGE_PEAKS):
        x0 = 0.25 + 0.5 * j / (RIDGE_PEAKS - 1)
        total += np.exp(-100.0 * np.sum((x - x0) ** 2, axis=1))
    return total * (100.0 / math.pi) ** 2 / RIDGE_PEAKS


# (name, vegas integrand, vegas domain, mcint args, factor from mcint's integral to vegas's, beta)
cases = [
    ("tutorial-4d", tutorial, [[-1, 1], [0, 1], [0, 1], [0, 1]],
     ["--function", "gaussian", "--dim", "4", "--a", "20,10,10,10", "--u", "0.75,0.5,0.5,0.5"],
     2 * 1013.2118364296088, 0.75),
    ("peak-8d", peak, 8 * [[0, 1]],
     ["--function", "gaussian", "--dim", "8", "--a", "10"], (10 / math.sqrt(math.pi)) ** 8, 0.75),
    ("ridge-4d", ridge, 4 * [[0, 1]], ["--function", "ridge", "--dim", "4"], 1.0, 0.75),
    ("ridge-4d-beta0", ridge, 4 * [[0, 1]], ["--function", "ridge", "--dim", "4"], 1.0, 0.0),
]


def theirs(f, domain, beta, seed):
    np.random.seed(seed)
    integ = vegas.Integrator(domain, alpha=0.5, beta=beta, maxinc_axis=1000)
    start = time.perf_counter()
    integ(f, nitn=5, neval=neval)
    r = integ(f, nitn=10, neval=neval)
    seconds = time.perf_counter() - start
    evals = 15 * integ.last_neval  # vegas spends at most neval per iteration
    return {"mean": r.mean, "sdev": r.sdev, "rel": r.sdev / abs(r.mean), "chi2_dof": r.chi2 / r.dof,
            "us_per_eval": 1e6 * seconds / evals, "evals": evals}


def ours(args, factor, beta, seed, threads):
    method = "vegas+" if beta > 0 else "vegas"
    extra = ["--beta", str(beta)] if beta > 0 else []
    out = subprocess.run(
        [mcint, "--threads", str(threads), "integrate", *args, "--method", method, "--evals", str(neval),
         "--warmup", "5", "--iterations", "10", "--alpha", "0.5", "--seed", str(seed), "--json", *extra],
        check=True, capture_output=True, text=True).stdout
    r = json.loads(out)
    return {"mean": r["estimate"] * factor, "sdev": r["std_error"] * factor,
            "rel": r["std_error"] / abs(r["estimate"]), "chi2_dof": r["chi2_dof"],
            "us_per_eval": 1e6 * r["elapsed_s"] / r["evaluations"], "evals": r["evaluations"]}


for rnd in range(rounds):
    for name, f, domain, args, factor, beta in cases:
        v = theirs(f, domain, beta, rnd)
        m1 = ours(args, factor, beta, rnd, 1)
        m2 = ours(args, factor, beta, rnd, 2)
        print(json.dumps({"round": rnd, "case": name, "vegas": v, "mcint_1_thread": m1,
                          "mcint_2_threads": m2,
                          "speedup_2_threads": v["us_per_eval"] / m2["us_per_eval"]}), flush=True)
