"""Time Mitsuba 3 on the reference Cornell box, for comparison with `mcint render --scene cornell`.

Same scene (mitsuba.cornell_box()), 256 x 256, 64 spp by default, path tracer with
max_depth = 8 (= `--max-depth 7` in mcint), once with Mitsuba's default Russian roulette from
depth 5 (= `mcint render --russian-roulette`, which starts at vertex 5 too) and once without
(rr_depth = 100, the estimator `mcint render` uses by default). Prints one JSON line per
variant and roulette setting with wall seconds per render (the first render includes JIT
compilation; the best of the later ones does not) and the mean pixel value.

    pip install mitsuba numpy
    # LLVM variant: Debian's libllvm19, then
    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 python3 scripts/mitsuba_cornell.py

Options: `--size N` (square image, default 256), `--spp S` (default 64), `--renders R` (renders
per setting, default 4 for LLVM and 2 for scalar), `--rr-depth D` (only that setting), then
variant names. `scripts/memory_cornell.sh` uses them to measure peak memory.
"""

import argparse
import json
import time

import mitsuba as mi
import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("--size", type=int, default=256)
parser.add_argument("--spp", type=int, default=64)
parser.add_argument("--renders", type=int, default=0)
parser.add_argument("--rr-depth", type=int, default=0)
parser.add_argument("variants", nargs="*", default=["llvm_ad_rgb", "scalar_rgb"])
args = parser.parse_args()

for variant in args.variants:
    mi.set_variant(variant)
    for rr_depth in [args.rr_depth] if args.rr_depth else [5, 100]:
        scene_dict = mi.cornell_box()
        scene_dict["sensor"]["film"]["width"] = args.size
        scene_dict["sensor"]["film"]["height"] = args.size
        scene_dict["sensor"]["sampler"]["sample_count"] = args.spp
        scene_dict["integrator"]["max_depth"] = 8
        scene_dict["integrator"]["rr_depth"] = rr_depth
        scene = mi.load_dict(scene_dict)
        times = []
        renders = args.renders or (4 if variant.startswith("llvm") else 2)
        for seed in range(renders):
            t = time.perf_counter()
            img = mi.render(scene, seed=seed)
            arr = np.array(img)
            times.append(time.perf_counter() - t)
        mean = arr.reshape(-1, arr.shape[-1])[:, :3].mean(axis=0)
        print(json.dumps({
            "variant": variant,
            "rr_depth": rr_depth,
            "first_s": round(times[0], 3),
            "best_later_s": round(min(times[1:]), 3) if len(times) > 1 else None,
            "mean_rgb": [round(float(m), 4) for m in mean],
        }), flush=True)
