"""Rings from a successor map, shared by the Gmsh comparison's scripts."""


def chain_rings(nxt):
    """The rings of {vertex: next vertex along its ring}, each as a list of vertex ids,
    starting from its smallest vertex, in order of those."""
    rings, seen = [], set()
    for s in sorted(nxt):
        if s in seen:
            continue
        ring, v = [], s
        while v not in seen:
            seen.add(v)
            ring.append(v)
            v = nxt[v]
        rings.append(ring)
    return rings
