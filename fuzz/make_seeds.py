#!/usr/bin/env python3
"""Writes the generated seed inputs of the byte-decoding harnesses (fuzz_validate,
fuzz_geometry) into corpus/validate and corpus/geometry. Seeded: the same files each run.
The text harnesses' seeds (.poly, .msh, .geojson) are written by hand."""
import os
import random
import struct

here = os.path.dirname(os.path.abspath(__file__))


def write(folder, name, data):
    os.makedirs(os.path.join(here, "corpus", folder), exist_ok=True)
    with open(os.path.join(here, "corpus", folder, name), "wb") as f:
        f.write(bytes(data))


def ring(hole, points, mode=0):
    """A region_bytes.hpp ring: header byte, then int8 grid points (mode 0..2)."""
    out = [(hole & 1) | (len(points) << 1) | (mode << 5)]
    for x, y in points:
        out += [x & 0xFF, y & 0xFF]
    return out


# fuzz_validate: byte 0 = roles-from-nesting bit | scale exponent (64 = 2^0) << 1.
unit = [64 << 1, 0, 0]
write("validate", "square_hole", unit + ring(0, [(0, 0), (10, 0), (10, 10), (0, 10)])
      + ring(1, [(2, 2), (2, 8), (8, 8), (8, 2)]))
write("validate", "nesting_three", [(64 << 1) | 1, 0, 0]
      + ring(0, [(0, 0), (100, 0), (100, 100), (0, 100)])
      + ring(0, [(10, 10), (90, 10), (90, 90), (10, 90)])
      + ring(0, [(40, 40), (60, 40), (60, 60), (40, 60)]))
write("validate", "touching", unit + ring(0, [(0, 0), (10, 0), (10, 10), (0, 10)])
      + ring(1, [(0, 0), (2, 8), (8, 8)]))
write("validate", "bowtie_repeats", unit + ring(0, [(0, 0), (10, 10), (10, 10), (10, 0), (0, 10)]))
raw = [3 << 5 | 3 << 1]
for v in (0.0, 0.0, 1.0, 0.0, float("nan"), 1.0):
    raw += list(struct.pack("<d", v))
write("validate", "nan", unit + raw)
write("validate", "tiny_far", [(10 << 1), 0x7F, 40] + ring(0, [(0, 0), (127, 0), (0, 127)]))

# fuzz_geometry: any bytes decode to a region; a few random ones of various lengths.
rng = random.Random(21)
for i, n in enumerate((16, 48, 96, 160, 256, 384, 512, 768)):
    data = [rng.randrange(256) for _ in range(n)]
    data[0] = 40 + rng.randrange(3) - 1  # scale near 1 for most seeds
    data[1] = 0 if i % 2 == 0 else 128 + 2 * rng.randrange(20)
    write("geometry", f"random_{i}", data)
