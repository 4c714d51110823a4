#!/usr/bin/env python3
"""Writes the large plain-mesh inputs of bench/plain_mesh_bench (never committed: they are generated each run).

  gen_plain_meshes.py torus OUT.stl NU NV    closed torus, 2*NU*NV triangles, binary STL (float32 corners)
  gen_plain_meshes.py cloud OUT.ply N [ascii] N uniform points in the unit cube (binary little-endian float32 PLY,
                                              or ascii with 9 significant digits)

The torus is watertight and outward-wound by construction (shared grid corners are bit-identical floats), so
`proxycook mass` and trimesh both accept it. numpy is used when present (fast); otherwise pure Python (slow but same
bytes).
"""
import math
import random
import struct
import sys


def torus_stl(path, nu, nv, big_r=1.0, small_r=0.35):
    count = 2 * nu * nv
    try:
        import numpy as np
    except ImportError:
        np = None
    with open(path, "wb") as out:
        out.write(b"binary torus for proxycook bench".ljust(80, b" "))
        out.write(struct.pack("<I", count))
        if np is not None:
            u = np.arange(nu) * (2 * np.pi / nu)
            v = np.arange(nv) * (2 * np.pi / nv)
            uu, vv = np.meshgrid(u, v, indexing="ij")
            ring = big_r + small_r * np.cos(vv)
            grid = np.stack([ring * np.cos(uu), ring * np.sin(uu), small_r * np.sin(vv)], axis=-1).astype("<f4")
            i = np.arange(nu)[:, None]
            j = np.arange(nv)[None, :]
            i1 = (i + 1) % nu
            j1 = (j + 1) % nv
            a = grid[i, j]
            b = grid[i1, j]
            c = grid[i1, j1]
            d = grid[i, j1]
            record = np.zeros((nu, nv, 2), dtype=[("n", "<f4", 3), ("p", "<f4", (3, 3)), ("attr", "<u2")])
            record["p"][:, :, 0] = np.stack([a, b, c], axis=2)
            record["p"][:, :, 1] = np.stack([a, c, d], axis=2)
            out.write(record.tobytes())
        else:
            def corner(i, j):
                uu = 2 * math.pi * (i % nu) / nu
                vv = 2 * math.pi * (j % nv) / nv
                ring = big_r + small_r * math.cos(vv)
                return (ring * math.cos(uu), ring * math.sin(uu), small_r * math.sin(vv))
            pack = struct.Struct("<12fH").pack
            for i in range(nu):
                for j in range(nv):
                    a, b, c, d = corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)
                    out.write(pack(0, 0, 0, *a, *b, *c, 0))
                    out.write(pack(0, 0, 0, *a, *c, *d, 0))


def cloud_ply(path, n, ascii_format):
    rng = random.Random(12345)
    header = "ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
    with open(path, "wb") as out:
        out.write((header % ("ascii" if ascii_format else "binary_little_endian", n)).encode())
        try:
            import numpy as np
            points = np.random.default_rng(12345).random((n, 3)).astype("<f4")
            if ascii_format:
                np.savetxt(out, points, fmt="%.9g")
            else:
                out.write(points.tobytes())
        except ImportError:
            for _ in range(n):
                p = (rng.random(), rng.random(), rng.random())
                out.write(("%.9g %.9g %.9g\n" % p).encode() if ascii_format else struct.pack("<3f", *p))


if __name__ == "__main__":
    if len(sys.argv) >= 5 and sys.argv[1] == "torus":
        torus_stl(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    elif len(sys.argv) >= 4 and sys.argv[1] == "cloud":
        cloud_ply(sys.argv[2], int(sys.argv[3]), len(sys.argv) > 4 and sys.argv[4] == "ascii")
    else:
        sys.exit(__doc__)
