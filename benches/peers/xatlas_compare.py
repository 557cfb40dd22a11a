"""xatlas with its defaults on the shared meshes, side by side with
`uvlab unwrap --seams charts --method lscm --pack`.

For each mesh: xatlas's time (segmentation, parametrization and packing), then both layouts
through `uvlab stats --json` (flips, overlaps, utilization, mean symmetric Dirichlet), and the
seam length over the square root of the surface area, computed here the same way for both:
an edge is a seam where its two faces' UVs differ at either end.

    pip install xatlas numpy
    python3 benches/peers/xatlas_compare.py [path/to/uvlab]
"""
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xatlas

ROOT = Path(__file__).resolve().parents[2]
MESHES = ROOT.parent / "shared" / "meshes"
UVLAB = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "release" / "uvlab")


def read_obj(path):
    v, f = [], []
    for line in open(path):
        p = line.split()
        if not p:
            continue
        if p[0] == "v":
            v.append([float(x) for x in p[1:4]])
        elif p[0] == "f":
            f.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
    return np.array(v), np.array(f, dtype=np.uint32)


def read_obj_uvs(path):
    """Positions, faces and per-corner UVs of an OBJ with vt."""
    v, vt, f, ft = [], [], [], []
    for line in open(path):
        p = line.split()
        if not p:
            continue
        if p[0] == "v":
            v.append([float(x) for x in p[1:4]])
        elif p[0] == "vt":
            vt.append([float(x) for x in p[1:3]])
        elif p[0] == "f":
            f.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
            ft.append([int(x.split("/")[1]) - 1 for x in p[1:4]])
    vt = np.array(vt)
    return np.array(v), np.array(f), vt[np.array(ft)]


def seam_ratio(v, f, corner_uv):
    sides = {}
    for fi, tri in enumerate(f):
        for k in range(3):
            a, b = int(tri[k]), int(tri[(k + 1) % 3])
            key = (min(a, b), max(a, b))
            uva, uvb = tuple(corner_uv[fi][k]), tuple(corner_uv[fi][(k + 1) % 3])
            sides.setdefault(key, []).append({a: uva, b: uvb})
    length = 0.0
    for (a, b), s in sides.items():
        if len(s) != 2 or s[0][a] != s[1][a] or s[0][b] != s[1][b]:
            length += float(np.linalg.norm(v[a] - v[b]))
    area = 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1).sum()
    return length / math.sqrt(area)


def stats(path):
    out = subprocess.run([UVLAB, "stats", str(path), "--json"], capture_output=True, text=True, check=True)
    s = json.loads(out.stdout)
    return s["flipped_triangles"], s["overlapping_pairs"], s["uv_area"], s["measures"]["symmetric-dirichlet"]["mean"]


def write_obj(path, v, f, vmapping, indices, uvs):
    with open(path, "w") as out:
        for p in v[vmapping]:
            out.write(f"v {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}\n")
        for uv in uvs:
            out.write(f"vt {uv[0]:.9g} {uv[1]:.9g}\n")
        for t in indices:
            a, b, c = (int(x) + 1 for x in t)
            out.write(f"f {a}/{a} {b}/{b} {c}/{c}\n")


def main():
    print("| mesh | tool | charts | time | utilization | mean sym. Dirichlet | seams / √area | flips | overlapping pairs |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in ["decimated-knight", "halftunnel", "spot", "fertility", "camelhead", "armadillo"]:
            v, f = read_obj(MESHES / f"{name}.obj")
            start = time.perf_counter()
            vmapping, indices, uvs = xatlas.parametrize(v, f)
            xatlas_s = time.perf_counter() - start
            xa = Path(tmp) / f"{name}_xatlas.obj"
            write_obj(xa, v, f, vmapping, indices, uvs)
            xv, xf, xuv = read_obj_uvs(xa)
            flips, overlaps, area, symd = stats(xa)
            charts = "n/a"  # the Python binding does not report it
            print(f"| {name} | xatlas | {charts} | {xatlas_s:.2f} s | {area:.3f} | {symd:.3f} | {seam_ratio(xv, xf, xuv):.1f} | {flips} | {overlaps} |")
            ours = Path(tmp) / f"{name}_uvlab.obj"
            report = Path(tmp) / f"{name}.json"
            start = time.perf_counter()
            subprocess.run([UVLAB, "unwrap", str(MESHES / f"{name}.obj"), "-o", str(ours), "--seams", "charts",
                            "--method", "lscm", "--pack", "--report", str(report)], capture_output=True, check=True)
            ours_s = time.perf_counter() - start
            r = json.loads(report.read_text())
            ov, of, ouv = read_obj_uvs(ours)
            flips, overlaps, area, symd = stats(ours)
            print(f"| {name} | uvlab | {r['chart_count']} | {ours_s:.2f} s | {area:.3f} | {symd:.3f} | {seam_ratio(ov, of, ouv):.1f} | {flips} | {overlaps} |")


if __name__ == "__main__":
    main()
