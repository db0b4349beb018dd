"""Time Mitsuba 3 on the reference Cornell box, for comparison with `mcint render --scene cornell`.

Same scene (mitsuba.cornell_box()), 256 x 256, 64 spp, path tracer with max_depth = 8
(= `--max-depth 7` in mcint), once with Mitsuba's default Russian roulette from depth 5
(= `mcint render --russian-roulette`, which starts at vertex 5 too) and once without
(rr_depth = 100, the estimator `mcint render` uses by default). Prints one JSON line per
variant and roulette setting with wall seconds per render (the first render includes JIT
compilation; the best of the later ones does not) and the mean pixel value.

    pip install mitsuba numpy
    # LLVM variant: Debian's libllvm19, then
    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 python3 scripts/mitsuba_cornell.py
"""

import json
import sys
import time

import mitsuba as mi
import numpy as np

variants = sys.argv[1:] or ["llvm_ad_rgb", "scalar_rgb"]
for variant in variants:
    mi.set_variant(variant)
    for rr_depth in [5, 100]:
        scene_dict = mi.cornell_box()
        scene_dict["sensor"]["film"]["width"] = 256
        scene_dict["sensor"]["film"]["height"] = 256
        scene_dict["sensor"]["sampler"]["sample_count"] = 64
        scene_dict["integrator"]["max_depth"] = 8
        scene_dict["integrator"]["rr_depth"] = rr_depth
        scene = mi.load_dict(scene_dict)
        times = []
        for seed in range(4 if variant.startswith("llvm") else 2):
            t = time.perf_counter()
            img = mi.render(scene, seed=seed)
            arr = np.array(img)
            times.append(time.perf_counter() - t)
        mean = arr.reshape(-1, arr.shape[-1])[:, :3].mean(axis=0)
        print(json.dumps({
            "variant": variant,
            "rr_depth": rr_depth,
            "first_s": round(times[0], 3),
            "best_later_s": round(min(times[1:]), 3),
            "mean_rgb": [round(float(m), 4) for m in mean],
        }), flush=True)
