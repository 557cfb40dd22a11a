#!/usr/bin/env python3
"""Times Blender's own unwrap (PyPI `bpy`, Blender as a module) on a shared mesh and writes its
UVs, so that uvlab's ABF++ and SLIM can be compared with Blender's "angle based" and "minimum
stretch" unwraps through one evaluator (`uvlab stats`, `shared/tools/uveval.py`).

    pip install bpy
    python3 benches/peers/blender_unwrap.py ../shared/meshes/camelhead.obj OUT_DIR

The time is the bare `bpy.ops.uv.unwrap` call (median of 3), in edit mode with every face
selected; the mesh is imported once. Blender is a peer for checking results, never a
dependency of uvlab.
"""
import os
import statistics
import sys
import time

import bpy


def main():
    path, out_dir = sys.argv[1], sys.argv[2]
    os.makedirs(out_dir, exist_ok=True)
    name = os.path.splitext(os.path.basename(path))[0]
    for method, iterations in (("ANGLE_BASED", None), ("MINIMUM_STRETCH", 20)):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        bpy.ops.wm.obj_import(filepath=path)
        obj = bpy.context.selected_objects[0]
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.mesh.select_all(action="SELECT")
        kwargs = {"method": method, "margin": 0.001}
        if iterations is not None:
            kwargs["iterations"] = iterations
        times = []
        for _ in range(3):
            start = time.perf_counter()
            bpy.ops.uv.unwrap(**kwargs)
            times.append(time.perf_counter() - start)
        bpy.ops.object.mode_set(mode="OBJECT")
        out = os.path.join(out_dir, f"{name}-blender-{method.lower()}.obj")
        bpy.ops.wm.obj_export(filepath=out, export_selected_objects=True, export_uv=True,
                              export_normals=False, export_materials=False,
                              forward_axis="Y", up_axis="Z")
        print(f"{name}: Blender {bpy.app.version_string} {method} "
              f"{statistics.median(times):.3f} s (median of 3) -> {out}")


if __name__ == "__main__":
    main()
