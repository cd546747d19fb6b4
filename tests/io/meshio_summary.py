"""Prints, as JSON, what meshio reads from a mesh file: its points, cell blocks
(type and connectivity), cell data and point data. Used by test_mesh_io to check that
paraquad's .msh and .vtu files are read by a third-party reader as written.

Usage: meshio_summary.py MESH_FILE OUTPUT_JSON
"""
import json
import sys

import meshio


def listify(a):
    return a.tolist() if hasattr(a, "tolist") else a


def main():
    mesh = meshio.read(sys.argv[1])
    summary = {
        "points": listify(mesh.points),
        "cells": [{"type": b.type, "data": listify(b.data)} for b in mesh.cells],
        "cell_data": {k: [listify(v) for v in blocks] for k, blocks in mesh.cell_data.items()},
        "point_data": {k: listify(v) for k, v in mesh.point_data.items()},
    }
    with open(sys.argv[2], "w") as f:
        json.dump(summary, f)


if __name__ == "__main__":
    main()
