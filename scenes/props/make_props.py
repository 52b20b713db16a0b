#!/usr/bin/env python3
"""Writes the small props of scenes/props/ (metres, +y up, origin at the base).

  bookshelf.obj   a 0.8 x 1.6 x 0.3 m shelf with four boards and some books
  plant_pot.ply   a tapered pot (ASCII PLY) with a rough bush on top
  ball.gltf       a 0.25 m ball (glTF 2.0, embedded buffer, base colour)

Run it again to regenerate them; the output is deterministic.
"""
import base64
import math
import random
import struct


def box(x0, y0, z0, x1, y1, z1):
    v = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
    # 0:(x0,y0,z0) 1:(x0,y0,z1) 2:(x0,y1,z0) 3:(x0,y1,z1) 4..7: x1
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6),
             (0, 2, 6, 4), (1, 5, 7, 3)]
    return v, quads


def write_obj(path):
    rnd = random.Random(3)
    parts = []
    w, h, d, t = 0.8, 1.6, 0.3, 0.025
    parts.append(("wood", box(-w / 2, 0, 0, -w / 2 + t, h, d)))
    parts.append(("wood", box(w / 2 - t, 0, 0, w / 2, h, d)))
    parts.append(("wood", box(-w / 2, 0, 0, w / 2, h, t)))
    for i in range(5):
        y = i * (h - t) / 4
        parts.append(("wood", box(-w / 2, y, 0, w / 2, y + t, d)))
    for shelf in range(4):
        x = -w / 2 + t + 0.01
        y = shelf * (h - t) / 4 + t
        while x < w / 2 - t - 0.06:
            bw = rnd.uniform(0.02, 0.06)
            bh = rnd.uniform(0.18, 0.33)
            parts.append(("book%d" % rnd.randrange(3),
                          box(x, y, 0.05, x + bw, y + bh, d - 0.02)))
            x += bw + rnd.uniform(0.0, 0.02)
    with open(path.replace(".obj", ".mtl"), "w") as f:
        for name, c in (("wood", (0.55, 0.38, 0.22)), ("book0", (0.7, 0.15, 0.1)),
                        ("book1", (0.15, 0.35, 0.6)), ("book2", (0.85, 0.8, 0.3))):
            f.write("newmtl %s\nKd %.3f %.3f %.3f\n\n" % ((name,) + c))
    with open(path, "w") as f:
        f.write("# bookshelf, metres, +y up\nmtllib bookshelf.mtl\n")
        base = 1
        for name, (v, quads) in parts:
            f.write("usemtl %s\n" % name)
            for p in v:
                f.write("v %.4f %.4f %.4f\n" % p)
            for q in quads:
                f.write("f %d %d %d %d\n" % tuple(base + i for i in q))
            base += len(v)


def lathe(profile, n):
    """Vertices and triangles of a surface of revolution about +y."""
    verts, tris = [], []
    for r, y in profile:
        for i in range(n):
            a = 2 * math.pi * i / n
            verts.append((r * math.cos(a), y, r * math.sin(a)))
    for j in range(len(profile) - 1):
        for i in range(n):
            a = j * n + i
            b = j * n + (i + 1) % n
            c = a + n
            e = b + n
            tris += [(a, c, e), (a, e, b)]
    return verts, tris


def write_ply(path):
    rnd = random.Random(5)
    pot_v, pot_t = lathe([(0.0, 0.0), (0.12, 0.0), (0.17, 0.3), (0.19, 0.32),
                          (0.19, 0.34), (0.0, 0.34)], 32)
    bush = []
    for j in range(11):
        phi = math.pi * j / 10
        for i in range(24):
            a = 2 * math.pi * i / 24
            r = 0.28 * (1 + 0.18 * rnd.uniform(-1, 1))
            bush.append((r * math.sin(phi) * math.cos(a), 0.6 + 0.3 * math.cos(phi) * 1.2,
                         r * math.sin(phi) * math.sin(a)))
    bush_t = []
    for j in range(10):
        for i in range(24):
            a = j * 24 + i
            b = j * 24 + (i + 1) % 24
            bush_t += [(a, a + 24, b + 24), (a, b + 24, b)]
    verts = [(p, (0.62, 0.3, 0.18)) for p in pot_v] + [(p, (0.2, 0.5, 0.15)) for p in bush]
    tris = pot_t + [tuple(i + len(pot_v) for i in t) for t in bush_t]
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment plant pot, metres, +y up\n")
        f.write("element vertex %d\n" % len(verts))
        f.write("property float x\nproperty float y\nproperty float z\n")
        f.write("property uchar red\nproperty uchar green\nproperty uchar blue\n")
        f.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(tris))
        for (x, y, z), c in verts:
            f.write("%.4f %.4f %.4f %d %d %d\n" % (x, y, z, *(int(255 * k) for k in c)))
        for t in tris:
            f.write("3 %d %d %d\n" % t)


def write_gltf(path):
    r, n, m = 0.125, 24, 12
    pos, nor, idx = [], [], []
    for j in range(m + 1):
        phi = math.pi * j / m
        for i in range(n + 1):
            a = 2 * math.pi * i / n
            d = (math.sin(phi) * math.cos(a), math.cos(phi), math.sin(phi) * math.sin(a))
            pos.append(tuple(r * k for k in d))
            nor.append(d)
    for j in range(m):
        for i in range(n):
            a = j * (n + 1) + i
            b, c = a + 1, a + n + 1
            idx += [a, c, c + 1, a, c + 1, b]
    data = b"".join(struct.pack("<3f", *p) for p in pos)
    data += b"".join(struct.pack("<3f", *p) for p in nor)
    data += b"".join(struct.pack("<H", i) for i in idx)
    nv = len(pos)
    lo = [min(p[k] for p in pos) for k in range(3)]
    hi = [max(p[k] for p in pos) for k in range(3)]
    import json
    gltf = {
        "asset": {"version": "2.0", "generator": "make_props.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1},
                                    "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.45, 0.1, 1.0],
                                                "metallicFactor": 0.0}}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," +
                            base64.b64encode(data).decode()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 12 * nv, "target": 34962},
            {"buffer": 0, "byteOffset": 12 * nv, "byteLength": 12 * nv, "target": 34962},
            {"buffer": 0, "byteOffset": 24 * nv, "byteLength": 2 * len(idx), "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": nv, "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": nv, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
    }
    with open(path, "w") as f:
        json.dump(gltf, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    import os
    here = os.path.dirname(os.path.abspath(__file__))
    write_obj(os.path.join(here, "bookshelf.obj"))
    write_ply(os.path.join(here, "plant_pot.ply"))
    write_gltf(os.path.join(here, "ball.gltf"))
