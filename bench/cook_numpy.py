#!/usr/bin/env python3
"""The peer of `proxycook cook` in bench/bench_cook: numpy + scipy doing the same job on the same skinned .glb.

  cook_numpy.py INPUT.glb OUTPUT.json [DENSITY]

What it does, as `proxycook cook INPUT.glb -o OUTPUT.json --assign dominant --coverage never` does at its core:
reads the GLB (its JSON chunk and BIN chunk: POSITION, JOINTS_0, WEIGHTS_0 and the skin's inverseBindMatrices;
float32 / unsigned byte or short joints / float or normalised weights, no sparse accessors, no Draco), gives each
vertex to its largest-weight joint, maps each joint's points into its bind frame (the inverse bind matrix), builds
their convex hull (scipy.spatial.ConvexHull, Qhull) and integrates the hull's volume, centre of mass and inertia
tensor about the centre (tetrahedra from the hull's centroid, Tonon's closed forms), at DENSITY kg/m^3 (default
1000; model units taken as metres). Writes one JSON object with a body per joint that has at least 4 points.
It does less than proxycook: no exact predicates or hull audit, no welding of duplicates, no seams, no merging of
small or flat bones, no metric frames, no overlap test or settings record; its time is a floor for the job.
"""
import json
import struct
import sys

import numpy as np
from scipy.spatial import ConvexHull

COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67 or version != 2:
        raise SystemExit(f"{path}: not a binary glTF 2.0")
    json_length, json_type = struct.unpack_from("<II", data, 12)
    gltf = json.loads(data[20:20 + json_length])
    bin_offset = 20 + json_length
    bin_length, _ = struct.unpack_from("<II", data, bin_offset)
    return gltf, memoryview(data)[bin_offset + 8:bin_offset + 8 + bin_length]


def accessor(gltf, blob, index):
    a = gltf["accessors"][index]
    view = gltf["bufferViews"][a["bufferView"]]
    dtype = np.dtype(DTYPES[a["componentType"]])
    n = COMPONENTS[a["type"]]
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    stride = view.get("byteStride", 0) or dtype.itemsize * n
    raw = np.frombuffer(blob, dtype=np.uint8, count=stride * (a["count"] - 1) + dtype.itemsize * n, offset=start)
    values = np.lib.stride_tricks.as_strided(raw, shape=(a["count"], n * dtype.itemsize), strides=(stride, 1))
    values = np.ascontiguousarray(values).view(dtype).reshape(a["count"], n)
    if a.get("normalized"):
        values = values.astype(np.float64) / np.iinfo(dtype).max
    return values


def hull_mass(points, density):
    """Volume, centre and inertia about the centre of the convex hull of `points` (n x 3 float64)."""
    hull = ConvexHull(points)
    origin = points[hull.vertices].mean(axis=0)
    tri = points[hull.simplices] - origin  # (m, 3, 3); Qhull's orientation is not fixed: orient each outward
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    flip = np.einsum("ij,ij->i", normals, tri[:, 0]) < 0
    tri[flip] = tri[flip][:, [0, 2, 1]]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))  # 6 x each tetrahedron's volume (apex at origin)
    volume = det.sum() / 6
    centre = (det[:, None] * (a + b + c)).sum(axis=0) / 24 / volume
    # Second moments of each tetrahedron (origin, a, b, c): integral of x_i x_j = det/120 (sum of products + ...).
    s = a + b + c
    second = (det[:, None, None] / 120) * (
        np.einsum("ni,nj->nij", a, a) + np.einsum("ni,nj->nij", b, b) + np.einsum("ni,nj->nij", c, c)
        + np.einsum("ni,nj->nij", s, s))
    moments = second.sum(axis=0) * density  # about the origin
    mass = density * volume
    moments -= mass * np.outer(centre, centre)  # about the centre
    inertia = np.trace(moments) * np.eye(3) - moments
    return volume, mass, centre + origin, inertia, len(hull.vertices), len(hull.simplices)


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    path, out_path = sys.argv[1], sys.argv[2]
    density = float(sys.argv[3]) if len(sys.argv) > 3 else 1000.0
    gltf, blob = read_glb(path)
    skin = gltf["skins"][0]
    joints_nodes = skin["joints"]
    ibm = accessor(gltf, blob, skin["inverseBindMatrices"]).astype(np.float64).reshape(-1, 4, 4).transpose(0, 2, 1)
    positions, owners = [], []
    for mesh in gltf["meshes"]:
        for primitive in mesh["primitives"]:
            attributes = primitive["attributes"]
            if "JOINTS_0" not in attributes:
                continue
            p = accessor(gltf, blob, attributes["POSITION"]).astype(np.float64)
            j = accessor(gltf, blob, attributes["JOINTS_0"]).astype(np.int64)
            w = accessor(gltf, blob, attributes["WEIGHTS_0"]).astype(np.float64)
            positions.append(p)
            owners.append(j[np.arange(len(j)), np.argmax(w, axis=1)])
    positions = np.concatenate(positions)
    owners = np.concatenate(owners)
    order = np.argsort(owners, kind="stable")
    owners, positions = owners[order], positions[order]
    starts = np.searchsorted(owners, np.arange(len(joints_nodes) + 1))
    homogeneous = np.hstack([positions, np.ones((len(positions), 1))])
    bodies = []
    for joint in range(len(joints_nodes)):
        begin, end = starts[joint], starts[joint + 1]
        if end - begin < 4:
            continue
        local = (homogeneous[begin:end] @ ibm[joint].T)[:, :3]
        volume, mass, centre, inertia, vertices, faces = hull_mass(local, density)
        node = joints_nodes[joint]
        bodies.append({"joint": joint, "node": node, "name": gltf["nodes"][node].get("name", ""),
                       "points": int(end - begin), "hullVertices": vertices, "hullTriangles": faces,
                       "volume": volume, "mass": mass, "centerOfMass": centre.tolist(),
                       "inertia": inertia.tolist()})
    with open(out_path, "w") as f:
        json.dump({"source": path, "bodies": bodies}, f, indent=2)
        f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
