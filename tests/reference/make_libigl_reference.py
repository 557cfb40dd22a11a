#!/usr/bin/env python3
"""Makes the libigl reference data that tests/peer_libigl.rs compares uvlab against.

libigl (PyPI `libigl`) is a peer for checking results, never a dependency of uvlab. Run from the
repository root with shared/ beside it:

    pip install libigl
    python3 tests/reference/make_libigl_reference.py

Writes, for camelhead (22,704 faces, one boundary loop):
  camelhead-lscm-pins.txt      the two LSCM pins, in uvlab's pins format (VERTEX U V, 0-based)
  camelhead-harmonic-boundary.txt  libigl's boundary loop mapped to the circle (VERTEX U V)
  camelhead-libigl.json        UVs of every 97th vertex from both methods, and libigl's mean
                               conformal ratio over the whole mesh

Everything is small on purpose (a few hundred lines): the test checks a sample of vertices to
1e-6 relative, and the summary within 1%.
"""
import importlib.metadata
import json
import os
import sys

import igl
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
MESH = os.path.join(HERE, "..", "..", "..", "shared", "meshes", "camelhead.obj")
SAMPLE_STEP = 97


def mean_conformal_ratio(v, f, uv):
    """Area-weighted mean of sigma1/sigma2 of each triangle's map (scale-free, so no
    normalization is needed for this measure)."""
    total, weighted = 0.0, 0.0
    for tri in f:
        p = v[tri]
        w = uv[tri]
        e1 = p[1] - p[0]
        e2 = p[2] - p[0]
        n = np.cross(e1, e2)
        area = 0.5 * np.linalg.norm(n)
        x = e1 / np.linalg.norm(e1)
        y = np.cross(n / np.linalg.norm(n), x)
        q = np.array([[e1 @ x, e2 @ x], [e1 @ y, e2 @ y]])
        d = np.array([w[1] - w[0], w[2] - w[0]]).T
        s = np.linalg.svd(d @ np.linalg.inv(q), compute_uv=False)
        weighted += area * s[0] / s[1]
        total += area
    return weighted / total


def main():
    v, f = igl.read_triangle_mesh(MESH)
    bnd = igl.boundary_loop(f)
    bnd_uv = igl.map_vertices_to_circle(np.asfortranarray(v), bnd.astype(np.int32))
    uv_harmonic = igl.harmonic(v, f, bnd, bnd_uv, 1)

    pins = np.array([bnd[0], bnd[len(bnd) // 2]], dtype=np.int64)
    pin_uv = np.array([[0.0, 0.0], [1.0, 0.0]])
    uv_lscm, _ = igl.lscm(v, f, pins, pin_uv)

    with open(os.path.join(HERE, "camelhead-lscm-pins.txt"), "w") as out:
        out.write("# camelhead LSCM pins used with libigl (tests/reference/make_libigl_reference.py)\n")
        for vertex, uv in zip(pins, pin_uv):
            out.write(f"{int(vertex)} {float(uv[0])!r} {float(uv[1])!r}\n")
    with open(os.path.join(HERE, "camelhead-harmonic-boundary.txt"), "w") as out:
        out.write("# camelhead boundary loop mapped to the unit circle by igl.map_vertices_to_circle\n")
        for vertex, uv in zip(bnd, bnd_uv):
            out.write(f"{int(vertex)} {float(uv[0])!r} {float(uv[1])!r}\n")
    sample = list(range(0, v.shape[0], SAMPLE_STEP))
    reference = {
        "libigl_version": importlib.metadata.version("libigl"),
        "mesh": "camelhead.obj",
        "sample_vertices": [int(i) for i in sample],
        "harmonic_uv": uv_harmonic[sample].tolist(),
        "lscm_uv": uv_lscm[sample].tolist(),
        "harmonic_mean_conformal_ratio": mean_conformal_ratio(v, f, uv_harmonic),
        "lscm_mean_conformal_ratio": mean_conformal_ratio(v, f, uv_lscm),
    }
    with open(os.path.join(HERE, "camelhead-libigl.json"), "w") as out:
        json.dump(reference, out, indent=1)
    print("lscm mean conformal ratio", reference["lscm_mean_conformal_ratio"], file=sys.stderr)
    print("harmonic mean conformal ratio", reference["harmonic_mean_conformal_ratio"], file=sys.stderr)


main()
