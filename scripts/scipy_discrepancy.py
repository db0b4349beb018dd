"""The centered discrepancy of the same points by mcint and by scipy, side by side.

Both on one thread (`mcint --threads 1`, scipy's default `workers=1`), on the points mcint
writes (`mcint points`), alternating the two in ROUNDS rounds (default 5); each round reports
the fastest of 5 computations of each. Prints one JSON line per round with both times and
both values (which agree to rounding).

    cargo build --release
    pip install scipy numpy
    python3 scripts/scipy_discrepancy.py [ROUNDS] [N] [D]
"""

import json
import subprocess
import sys
import time

import numpy as np
from scipy.stats import qmc

rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
n = sys.argv[2] if len(sys.argv) > 2 else "4096"
d = sys.argv[3] if len(sys.argv) > 3 else "4"
mcint = "target/release/mcint"
design = ["--sampler", "sobol", "--dim", d, "--samples", n, "--seed", "1"]
csv = subprocess.run([mcint, "points", *design], capture_output=True, text=True, check=True)
points = np.loadtxt(csv.stdout.splitlines(), delimiter=",")
for r in range(rounds):
    out = subprocess.run(
        [mcint, "--threads", "1", "discrepancy", *design, "--kind", "CD", "--repeat", "5", "--json"],
        capture_output=True, text=True, check=True,
    )
    ours = json.loads(out.stdout)
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        value = qmc.discrepancy(points, method="CD", workers=1)
        best = min(best, time.perf_counter() - t)
    print(json.dumps({
        "round": r + 1,
        "points": int(n),
        "dim": int(d),
        "mcint_ms": round(ours["seconds"] * 1e3, 2),
        "scipy_ms": round(best * 1e3, 2),
        "ratio": round(best / ours["seconds"], 2),
        "mcint_value": ours["value"],
        "scipy_value": float(value),
    }), flush=True)
