"""xatlas with its defaults on the shared meshes, side by side with
`uvlab unwrap --seams charts --pack` (its default method and margin), in one run.

Both layouts go through the one evaluator, `../shared/tools/uveval.py`: charts, seam length
over the square root of the surface area (xatlas's split vertices are written back as
their input vertices, so a seam is an interior edge counted once, not two boundaries), utilization of the bounding square, symmetric Dirichlet
(mean and 95th percentile), flips and overlapping pairs. xatlas's time is its bare
`xatlas.parametrize` call; uvlab's is the whole command, file reading and writing included.

    pip install xatlas numpy scipy
    python3 benches/peers/xatlas_compare.py [path/to/uvlab]
"""
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xatlas

ROOT = Path(__file__).resolve().parents[2]
MESHES = ROOT.parent / "shared" / "meshes"
UVEVAL = ROOT.parent / "shared" / "tools" / "uveval.py"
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


def uveval(path):
    """The shared evaluator's figures for one layout (its last line is the JSON)."""
    out = subprocess.run([sys.executable, str(UVEVAL), str(path)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def write_obj(path, v, vmapping, indices, uvs):
    """xatlas's layout as an OBJ over the input's own vertices: each corner names its input
    vertex (`vmapping` undoes xatlas's split) and its own UV, so a seam is an edge whose two
    faces use different UVs, as uveval reads it, not a boundary."""
    with open(path, "w") as out:
        for p in v:
            out.write(f"v {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}\n")
        for uv in uvs:
            out.write(f"vt {uv[0]:.9g} {uv[1]:.9g}\n")
        for t in indices:
            corners = " ".join(f"{int(vmapping[x]) + 1}/{int(x) + 1}" for x in t)
            out.write(f"f {corners}\n")


def row(name, tool, seconds, d):
    return (f"| {name} | {tool} | {d['charts']} | {d['seam_length_normalized']:.2f} | "
            f"{d['uv_bbox_square_utilization']:.3f} | {d['sym_dirichlet_mean']:.4f} | "
            f"{d['sym_dirichlet_p95']:.3f} | {d['flipped']} | {d['overlap_pairs']} | {seconds:.2f} s |")


def main():
    print("| mesh | tool | charts | seams / √area | utilization | mean sym. Dirichlet | p95 | flips | overlapping pairs | time |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in ["decimated-knight", "halftunnel", "spot", "fertility", "camelhead", "armadillo"]:
            v, f = read_obj(MESHES / f"{name}.obj")
            # xatlas: the bare library call (charts, parametrization, packing).
            start = time.perf_counter()
            vmapping, indices, uvs = xatlas.parametrize(v, f)
            xatlas_s = time.perf_counter() - start
            xa = Path(tmp) / f"{name}_xatlas.obj"
            write_obj(xa, v, vmapping, indices, uvs)
            print(row(name, "xatlas", xatlas_s, uveval(xa)))
            # uvlab: the whole command (load, charts, solve, pack, measure, write).
            ours = Path(tmp) / f"{name}_uvlab.obj"
            start = time.perf_counter()
            subprocess.run([UVLAB, "unwrap", str(MESHES / f"{name}.obj"), "-o", str(ours), "--seams", "charts",
                            "--pack"], capture_output=True, check=True)
            ours_s = time.perf_counter() - start
            print(row(name, "uvlab", ours_s, uveval(ours)))


if __name__ == "__main__":
    main()
