#!/usr/bin/env python3
"""Times libigl's LSCM and harmonic on camelhead with the pins and boundary of
tests/reference/, median of 5 runs, for the side-by-side table in docs/PERFORMANCE.md.

    pip install libigl && python3 benches/peers/libigl_timings.py
"""
import os
import statistics
import time

import igl
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
v, f = igl.read_triangle_mesh(os.path.join(ROOT, "..", "shared", "meshes", "camelhead.obj"))


def median_ms(run, repeats=5):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


bnd = igl.boundary_loop(f)
bnd_uv = igl.map_vertices_to_circle(np.asfortranarray(v), bnd.astype(np.int32))
pins = np.array([bnd[0], bnd[len(bnd) // 2]], dtype=np.int64)
pin_uv = np.array([[0.0, 0.0], [1.0, 0.0]])
print(f"libigl {igl.__name__} lscm camelhead: {median_ms(lambda: igl.lscm(v, f, pins, pin_uv)):.1f} ms")
print(f"libigl harmonic camelhead: {median_ms(lambda: igl.harmonic(v, f, bnd, bnd_uv, 1)):.1f} ms")
