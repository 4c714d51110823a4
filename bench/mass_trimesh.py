#!/usr/bin/env python3
"""The peer of `proxycook mass` in bench/plain_mesh_bench: trimesh (numpy) doing the same job on the same file.

  mass_trimesh.py MESH [DENSITY]

Loads the file (trimesh welds identical vertices, as proxycook does), checks that the surface is closed and
consistently wound (as proxycook does before it integrates), and computes volume, centre of mass and inertia.
Prints one JSON line; exit 4 when the surface is not closed, as proxycook.
"""
import json
import sys

import trimesh


def main():
    path = sys.argv[1]
    density = float(sys.argv[2]) if len(sys.argv) > 2 else 1000.0
    mesh = trimesh.load(path, force="mesh", process=True)
    if not (mesh.is_watertight and mesh.is_winding_consistent):
        print(json.dumps({"file": path, "closed": False}))
        return 4
    mesh.density = density
    props = mesh.mass_properties
    print(json.dumps({"file": path, "closed": True, "vertices": len(mesh.vertices), "triangles": len(mesh.faces),
                      "volume": float(props["volume"]), "mass": float(props["mass"]),
                      "centerOfMass": [float(c) for c in props["center_mass"]],
                      "inertia": [[float(c) for c in row] for row in props["inertia"]]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
