#!/usr/bin/env python3
"""Writes assets/mug.obj, uvlab's embedded default mesh: a coffee mug modelled from scratch.

The body is a thick-walled surface of revolution (outer wall, rounded rim, inner wall, bottoms),
closed, genus 0. The handle is a tube swept along an arc with rounded ends buried in the wall,
a second closed genus-0 piece. Neither has a boundary, so unwrapping needs a seam on each: a
good first demonstration of why seams exist. Deterministic: same script, same bytes.

Usage: python3 assets/make_mug.py > assets/mug.obj
"""
import math

SEGMENTS = 64  # around the axis


def profile():
    """(radius, height) from the outer bottom centre, round the mug, to the inner bottom centre."""
    pts = []
    outer, inner, height, bottom = 1.0, 0.88, 2.2, 0.14
    foot = 0.08  # rounding radius at the outer foot
    # outer bottom, from the axis outwards
    for i in range(0, 6):
        pts.append(((outer - foot) * i / 6, 0.0))
    for i in range(0, 5):  # rounded foot
        a = -math.pi / 2 + (math.pi / 2) * i / 4
        pts.append((outer - foot + foot * math.cos(a), foot + foot * math.sin(a)))
    # outer wall, with a slight belly
    for i in range(1, 16):
        t = i / 16
        y = foot + (height - foot) * t
        pts.append((outer + 0.04 * math.sin(math.pi * t), y))
    # rounded rim
    rim_r = (outer - inner) / 2
    cx = (outer + inner) / 2
    for i in range(0, 9):
        a = (math.pi) * i / 8
        pts.append((cx + rim_r * math.cos(a), height + rim_r * math.sin(a)))
    # inner wall, downwards
    for i in range(1, 15):
        t = i / 15
        y = height - (height - bottom - 0.06) * t
        pts.append((inner + 0.035 * math.sin(math.pi * (1 - t)) * 0.5, y))
    # inner bottom rounding, then towards the axis
    for i in range(1, 4):
        a = math.pi - (math.pi / 2) * i / 3
        pts.append((inner - 0.06 + 0.06 * math.cos(a) + 0.06, bottom + 0.06 - 0.06 * math.sin(a)))
    for i in range(1, 6):
        pts.append(((inner - 0.06) * (1 - i / 6), bottom))
    pts.append((0.0, bottom))
    return pts


def body():
    verts, faces = [], []
    prof = profile()
    rings = []
    for r, y in prof:
        if r == 0.0:
            rings.append([len(verts)])
            verts.append((0.0, y, 0.0))
            continue
        ring = []
        for k in range(SEGMENTS):
            a = 2 * math.pi * k / SEGMENTS
            ring.append(len(verts))
            verts.append((r * math.cos(a), y, -r * math.sin(a)))
        rings.append(ring)
    for a, b in zip(rings, rings[1:]):
        for k in range(SEGMENTS):
            k1 = (k + 1) % SEGMENTS
            if len(a) == 1:
                faces.append((a[0], b[k], b[k1]))
            elif len(b) == 1:
                faces.append((a[k], b[0], a[k1]))
            else:
                faces.append((a[k], b[k], b[k1]))
                faces.append((a[k], b[k1], a[k1]))
    return verts, faces


def handle():
    """A tube of radius 0.11 along an arc outside the wall at +x, ends closed by hemispheres."""
    verts, faces = [], []
    around, along = 20, 36
    tube = 0.11
    cx, cy, arc_r = 0.92, 1.15, 0.62  # arc centre near the wall, in the xz... xy plane
    start, end = math.radians(72), math.radians(-78)
    rings = []

    def frame(t):
        a = start + (end - start) * t
        centre = (cx + arc_r * math.cos(a), cy + arc_r * math.sin(a), 0.0)
        normal = (math.cos(a), math.sin(a), 0.0)  # in-plane, away from the arc centre
        return centre, normal

    def add_ring(centre, normal, radius, squash=1.0):
        ring = []
        for k in range(around):
            phi = 2 * math.pi * k / around
            c, s = math.cos(phi), math.sin(phi)
            # cross-section: in-plane normal and z, slightly flattened like a real handle
            x = centre[0] + radius * c * normal[0]
            y = centre[1] + radius * c * normal[1]
            z = centre[2] + radius * 1.25 * squash * s
            ring.append(len(verts))
            verts.append((x, y, z))
        rings.append(ring)

    # start cap (pole, then shrinking rings), body, end cap
    def tangent(t):
        a = start + (end - start) * t
        sgn = 1 if end > start else -1
        return (-math.sin(a) * sgn, math.cos(a) * sgn, 0.0)

    c0, n0 = frame(0.0)
    t0 = tangent(0.0)
    rings.append([len(verts)])
    verts.append(tuple(c0[i] - t0[i] * tube for i in range(3)))
    for i in range(1, 5):
        a = (math.pi / 2) * i / 5
        off = -math.cos(a) * tube
        add_ring(tuple(c0[i2] + t0[i2] * off for i2 in range(3)), n0, tube * math.sin(a))
    for j in range(along + 1):
        c, n = frame(j / along)
        add_ring(c, n, tube)
    c1, n1 = frame(1.0)
    t1 = tangent(1.0)
    for i in range(4, 0, -1):
        a = (math.pi / 2) * i / 5
        off = math.cos(a) * tube
        add_ring(tuple(c1[i2] + t1[i2] * off for i2 in range(3)), n1, tube * math.sin(a))
    rings.append([len(verts)])
    verts.append(tuple(c1[i] + t1[i] * tube for i in range(3)))
    for a, b in zip(rings, rings[1:]):
        for k in range(around):
            k1 = (k + 1) % around
            if len(a) == 1:
                faces.append((a[0], b[k1], b[k]))
            elif len(b) == 1:
                faces.append((a[k], a[k1], b[0]))
            else:
                faces.append((a[k], a[k1], b[k1]))
                faces.append((a[k], b[k1], b[k]))
    return verts, faces


def signed_volume(verts, faces):
    vol = 0.0
    for a, b, c in faces:
        p, q, r = verts[a], verts[b], verts[c]
        vol += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0])
                + p[2] * (q[0] * r[1] - q[1] * r[0])) / 6
    return vol


def main():
    out = ["# uvlab default mesh: a mug, modelled by assets/make_mug.py (CC0)"]
    verts, faces = [], []
    for name, (v, f) in (("body", body()), ("handle", handle())):
        if signed_volume(v, f) < 0:  # outward normals: counter-clockwise seen from outside
            f = [(a, c, b) for a, b, c in f]
        base = len(verts)
        verts += v
        faces.append((name, [(a + base, b + base, c + base) for a, b, c in f]))
    for x, y, z in verts:
        out.append(f"v {x:.6f} {y - 1.1:.6f} {z:.6f}")
    for name, fs in faces:
        out.append(f"o {name}")
        for a, b, c in fs:
            out.append(f"f {a + 1} {b + 1} {c + 1}")
    print("\n".join(out))


main()
