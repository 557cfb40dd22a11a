#!/usr/bin/env python3
"""Makes the libigl SLIM reference that tests/peer_libigl.rs compares uvlab's SLIM against,
and times libigl's SLIM, the bare library call, for docs/PERFORMANCE.md.

libigl (PyPI `libigl`) is a peer for checking results, never a dependency of uvlab. Run from the
repository root with shared/ beside it:

    pip install libigl scipy
    python3 tests/reference/make_libigl_slim_reference.py [MESH.obj ...]

The start is Tutte's embedding as uvlab computes it: the boundary loop mapped to the unit circle
by arc length (igl.map_vertices_to_circle), interior vertices at the uniform-weight average of
their neighbours. SLIM then runs 20 iterations of the symmetric Dirichlet energy, no pins.

Writes tests/reference/camelhead-libigl-slim.json: the area-weighted mean symmetric Dirichlet
energy (1 for an isometry) of the start and after each iteration (the energy SLIM minimizes, over
the mesh's area, at the map's own scale),
and libigl's flipped-triangle count at the end. Other meshes given on the command line are only
timed and printed. Also prints libigl's ARAP (100 iterations from its harmonic start): its time and
how many triangles it folds.
"""
import importlib.metadata
import json
import os
import sys
import time

import igl
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

HERE = os.path.dirname(os.path.abspath(__file__))
CAMELHEAD = os.path.join(HERE, "..", "..", "..", "shared", "meshes", "camelhead.obj")
ITERATIONS = 20


def tutte(v, f):
    """Uniform-weight harmonic map with the boundary on the unit circle by arc length."""
    bnd = igl.boundary_loop(f)
    bnd_uv = igl.map_vertices_to_circle(np.asfortranarray(v), bnd.astype(np.int32))
    n = v.shape[0]
    adjacency = igl.adjacency_matrix(f).astype(float)
    laplacian = scipy.sparse.diags(np.asarray(adjacency.sum(axis=1)).ravel()) - adjacency
    interior = np.setdiff1d(np.arange(n), bnd)
    uv = np.zeros((n, 2))
    uv[bnd] = bnd_uv
    lii = laplacian[interior][:, interior].tocsc()
    lib = laplacian[interior][:, bnd]
    solve = scipy.sparse.linalg.factorized(lii)
    for axis in range(2):
        uv[interior, axis] = solve(-lib @ bnd_uv[:, axis])
    return uv


def mean_symmetric_dirichlet(v, f, uv):
    """Area-weighted mean of (sigma1^2 + sigma1^-2 + sigma2^2 + sigma2^-2) / 4 over the
    triangles: 1 for an isometry, as uvlab reports it."""
    p0, p1, p2 = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    normal = np.cross(e1, e2)
    double_area = np.linalg.norm(normal, axis=1)
    x = e1 / np.linalg.norm(e1, axis=1)[:, None]
    y = np.cross(normal / double_area[:, None], x)
    q = np.stack(
        [np.stack([np.sum(e1 * x, 1), np.sum(e2 * x, 1)], 1),
         np.stack([np.sum(e1 * y, 1), np.sum(e2 * y, 1)], 1)], 1)
    w0, w1, w2 = uv[f[:, 0]], uv[f[:, 1]], uv[f[:, 2]]
    d = np.stack([w1 - w0, w2 - w0], 2)
    jacobian = d @ np.linalg.inv(q)
    frobenius = np.sum(jacobian**2, axis=(1, 2))
    det = np.linalg.det(jacobian)
    energy = (frobenius + frobenius / det**2) / 4.0
    return float(np.sum(0.5 * double_area * energy) / np.sum(0.5 * double_area))


def run(path):
    v, f = igl.read_triangle_mesh(path)
    start = tutte(v, f)
    energies = [mean_symmetric_dirichlet(v, f, start)]
    began = time.perf_counter()
    data = igl.slim_precompute(
        v, f, start, igl.MappingEnergyType.SYMMETRIC_DIRICHLET,
        np.zeros(0, dtype=np.int32), np.zeros((0, 2)), 0.0)
    uv = start
    solve_time = 0.0
    for _ in range(ITERATIONS):
        t = time.perf_counter()
        uv = igl.slim_solve(data, 1)
        solve_time += time.perf_counter() - t
        energies.append(mean_symmetric_dirichlet(v, f, uv))
    total = time.perf_counter() - began
    flipped = int(np.count_nonzero(igl.flipped_triangles(uv, f))) if len(igl.flipped_triangles(uv, f)) else 0
    print(f"{os.path.basename(path)}: {f.shape[0]} faces, libigl SLIM {ITERATIONS} iterations "
          f"{solve_time:.3f} s (with precompute {total:.3f} s), mean symmetric Dirichlet "
          f"{energies[0]:.4f} -> {energies[-1]:.4f}, flipped {flipped}")
    return {"libigl_version": importlib.metadata.version("libigl"), "faces": int(f.shape[0]),
            "iterations": ITERATIONS, "energies": energies, "flipped": flipped,
            "seconds": solve_time}


def arap(path, iterations=100):
    """libigl's ARAP parametrization from its harmonic start (the tutorial's), for the flip
    count uvlab's ARAP is checked against and the time of the bare call."""
    v, f = igl.read_triangle_mesh(path)
    bnd = igl.boundary_loop(f)
    bnd_uv = igl.map_vertices_to_circle(np.asfortranarray(v), bnd.astype(np.int32))
    start = igl.harmonic(v, f, bnd, bnd_uv, 1)
    began = time.perf_counter()
    data = igl.ARAPData()
    data.max_iter = iterations
    igl.arap_precomputation(v, f, 2, np.zeros(0, dtype=np.int32), data)
    uv = igl.arap_solve(np.zeros((0, 2)), data, start)
    seconds = time.perf_counter() - began
    print(f"{os.path.basename(path)}: libigl ARAP {iterations} iterations {seconds:.3f} s, "
          f"flipped {len(igl.flipped_triangles(uv, f))}")


def main():
    arap(CAMELHEAD)
    result = run(CAMELHEAD)
    with open(os.path.join(HERE, "camelhead-libigl-slim.json"), "w") as out:
        json.dump(result, out, indent=1)
        out.write("\n")
    for path in sys.argv[1:]:
        run(path)


if __name__ == "__main__":
    main()
