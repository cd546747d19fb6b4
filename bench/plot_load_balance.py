#!/usr/bin/python3
"""Load balance of a `paraquad mesh --report R.json` run (the paper's Fig. 9a analogue):
per-part meshing time and quads, sorted by part id, with the mean, as a PNG.

  bench/plot_load_balance.py R.json OUT.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    report = json.load(open(argv[1]))
    parts = sorted(report["per_part"], key=lambda p: p["part"])
    ids = [p["part"] for p in parts]
    secs = [p["mesh_s"] for p in parts]
    quads = [p["n_quads"] for p in parts]
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    a.bar(ids, secs, color="#3b75af")
    mean = sum(secs) / len(secs)
    a.axhline(mean, color="k", lw=1, ls="--", label=f"mean {mean:.3f} s, max/mean {max(secs) / mean:.2f}")
    a.set_ylabel("meshing time (s)")
    a.legend()
    b.bar(ids, quads, color="#5fa35f")
    qmean = sum(quads) / len(quads)
    b.axhline(qmean, color="k", lw=1, ls="--", label=f"mean {qmean:.0f}, max/mean {max(quads) / qmean:.2f}")
    b.set_ylabel("quads")
    b.set_xlabel("part")
    b.legend()
    p = report["params"]
    fig.suptitle(f"{report['input']['source']} — {p['method']}, k = {p['k']}, "
                 f"{p['threads']} threads, {p['ranks']} ranks")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=100)


if __name__ == "__main__":
    main(sys.argv)
