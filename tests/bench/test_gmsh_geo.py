#!/usr/bin/python3
"""bench/gmsh_geo.py halves each ring for Gmsh's full-quad mode; where two halved chords
would cross (a hooked spike of a coastline), it keeps the dropped vertices back: on a
boundary that crosses itself Gmsh splits edges and retries, and then leaves the surface
empty (the Gulf of Mexico at 400 m: still retrying after 20 minutes). Regression test GmshGeo.HalvedChordsCrossAtAHook.

  test_gmsh_geo.py BENCH_DIR GMSH
"""
import itertools
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, sys.argv[1])
import gmsh_geo  # noqa: E402


def crossings(rings):
    """Pairs of segments of the rings that meet other than at a shared end (brute force)."""
    segs = [(r[k], r[(k + 1) % len(r)], (ri, k), (ri, (k + 1) % len(r)))
            for ri, r in enumerate(rings) for k in range(len(r))]
    out = []
    for (p, q, u, v), (a, b, m, n) in itertools.combinations(segs, 2):
        if {u, v} & {m, n}:
            continue
        if gmsh_geo._cross(p, q, a, b):
            out.append(((u, v), (m, n)))
    return out


def check(cond, what):
    if not cond:
        print("FAILED:", what)
        sys.exit(1)


# A hook: out to the tip (10, 0) along a bulge through (5, -2), back just inside it through
# (7, -1), then up to (3, 0.5): the halved chords (0,0)-(10,0) and (7,-1)-(3,0.5) cross.
hook = [(0, 0), (5, -2), (10, 0), (9, -0.2), (7, -1), (5, -0.5), (3, 0.5), (0, 3), (-3, 3),
        (-3, -3)]
square = [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2), (0, 1)]
hole = [(0.5, 0.5), (0.5, 1.0), (0.5, 1.5), (1.0, 1.5), (1.5, 1.5), (1.5, 1.0)]

check(not crossings([hook]), "the hook is a simple ring")
check(crossings([hook[::2]]), "halving the hook makes crossing chords (the case tested)")
rings, kept_back = gmsh_geo.halved_rings([hook])
check(not crossings(rings), f"halved_rings leaves no crossing chords: {rings}")
check(kept_back > 0, "halved_rings kept a dropped vertex back")
check(all(p in hook for p in rings[0]), "halved_rings keeps only the ring's own vertices")
check(len(rings[0]) < len(hook), "halved_rings still drops the vertices it can")

rings, kept_back = gmsh_geo.halved_rings([square, hole])
check(kept_back == 0 and rings == [square[::2], hole[::2]],
      f"without crossings every other vertex, as before: {rings}")

# Gmsh meshes the repaired hook into quads (the halved one: retries, then no element).
with tempfile.TemporaryDirectory() as tmp:
    poly = os.path.join(tmp, "hook.poly")
    with open(poly, "w") as f:
        f.write(f"{len(hook)} 2 0 0\n")
        for k, (x, y) in enumerate(hook):
            f.write(f"{k + 1} {x} {y}\n")
        f.write(f"{len(hook)} 0\n")
        for k in range(len(hook)):
            f.write(f"{k + 1} {k + 1} {(k + 1) % len(hook) + 1}\n")
        f.write("0\n")
    geo, msh = os.path.join(tmp, "hook.geo"), os.path.join(tmp, "hook.msh")
    subprocess.run([sys.executable, os.path.join(sys.argv[1], "gmsh_geo.py"), poly, geo, "0.5",
                    "8"], check=True)
    r = subprocess.run([sys.argv[2], geo, "-2", "-o", msh], capture_output=True, text=True,
                       timeout=120)
    check(r.returncode == 0 and os.path.getsize(msh) > 0, f"Gmsh meshes the repaired hook: {r.stdout[-400:]}")
    check("intersections in the 1D mesh" not in r.stdout, "Gmsh sees no crossing boundary")
    import meshio
    cells = {c.type: len(c.data) for c in meshio.read(msh).cells}
    check(cells.get("quad", 0) > 0 and cells.get("triangle", 0) == 0,
          f"Gmsh's mesh of the repaired hook is all quads: {cells}")
print("ok")
