#!/usr/bin/python3
"""Markdown of bench/headline.sh's results (one JSON object a line), ready for RESULTS.md.

  headline_table.py RESULTS.jsonl --command C --commit C --machine M --gmsh V --when W
                    --load L --load-end L --mode M --timeout S [--note TEXT]

Every figure is printed for both meshers; the ratios are oriented so that a value above 1
favours paraquad, and each SJ column names the side ahead, whichever it is.
"""
import argparse
import json
import os


def fmt_int(n):
    return f"{n:,}".replace(",", " ")


def check_cell(rec):
    """How tests/tools/check.py's figures compare with `paraquad quality`'s."""
    c, m = rec.get("check"), rec.get("mesh")
    if c is None:
        return "not run"
    if "error" in c:
        return "error: " + str(c["error"])[:80]
    if m is None:
        return f"valid {c.get('valid')}, {c.get('n_quads')} quads"
    same = (c.get("valid") == m["valid"] and c.get("n_quads") == m["n_quads"]
            and c.get("n_non_quads") == m["n_non_quads"]
            and c.get("singularities") == m["singularities"]
            and c.get("singularities_boundary") == m["singularities_boundary"]
            and abs(c.get("sj_min", 9) - m["sj_min"]) < 1e-9
            and abs(c.get("sj_mean", 9) - m["sj_mean"]) < 1e-9)
    if same:
        return "agrees"
    diffs = [f"{k} {c.get(k)}" for k in ("valid", "n_quads", "n_non_quads", "singularities",
                                           "singularities_boundary", "sj_min", "sj_mean")
             if c.get(k) != m.get(k)]
    return "differs: " + ", ".join(diffs)


def row(case, rec):
    m = rec.get("mesh")
    if rec.get("stopped"):
        return (f"| {case} | {rec['mesher']} | stopped after {rec['wall']:.0f} s at "
                f"{rec['rss_kb'] / 1024:.0f} MiB ({rec['stopped']}) |" + " |" * 13)
    if m is None:
        return (f"| {case} | {rec['mesher']} | no quality report "
                f"({rec.get('quality_error', '')}) |" + " |" * 13)
    q = m["n_quads"]
    valid = "yes" if m["valid"] else "**no**: " + "; ".join(m.get("problems") or [])
    return (f"| {case} | {rec['mesher']} | {fmt_int(q)} | {m['n_non_quads']} | {rec['wall']:.2f} | "
            f"{rec['cpu']:.2f} | {fmt_int(round(q / rec['wall']))} | {rec['rss_kb'] / 1024:.1f} | "
            f"{rec['rss_kb'] * 1024 / max(q, 1):.0f} | {m['sj_mean']:.4f} | {m['sj_std']:.4f} | "
            f"{m['sj_min']:.3f} | {fmt_int(m['singularities'])} | "
            f"{fmt_int(m['singularities_boundary'])} | {valid} | {check_cell(rec)} |")


def ahead(p, g, higher_better, digits):
    if round(p, digits) == round(g, digits):
        side = "level"
    else:
        side = "paraquad" if (p > g) == higher_better else "**Gmsh**"
    return f"{p:.{digits}f} / {g:.{digits}f}: {side}"


def ratio(num, den, digits=1):
    if den == 0:
        return "∞" if num else "level (0 / 0)"
    return f"{num / den:.{digits}f}×"


def count_ratio(pq, gm):
    """Gmsh's count over paraquad's: above 1 paraquad has fewer; Gmsh ahead is named."""
    s = ratio(gm, pq, 2)
    return s + (" (**Gmsh fewer**)" if gm < pq else "")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    for k in ("command", "commit", "machine", "gmsh", "when", "load", "load_end", "mode", "timeout"):
        ap.add_argument("--" + k.replace("_", "-"), required=True)
    ap.add_argument("--note", default=os.environ.get("NOTE", ""))
    a = ap.parse_args()
    recs = [json.loads(ln) for ln in open(a.results) if ln.strip()]
    pairs = {r["case"]: r for r in recs if r["kind"] == "pair"}
    again = {r["case"]: r for r in recs if r["kind"] == "again"}
    out = []
    out.append(f"Command: `{a.command}` ({a.mode} mode) — commit `{a.commit}`, {a.when}.  ")
    out.append(f"Machine: {a.machine}; load average (1, 5, 15 min) {a.load} at the start, "
               f"{a.load_end} at the end. {a.gmsh and 'Gmsh ' + a.gmsh + ','} timeout "
               f"{a.timeout} s per Gmsh run.  ")
    if a.note:
        out.append(a.note + "  ")
    out.append("Each pair: paraquad prepares the input's boundary at h; Gmsh meshes that boundary "
               "at h (frontal-Delaunay for quads, blossom full-quad recombination, which splits "
               "every edge); paraquad meshes the same rings split at their midpoints at h/2. One "
               "thread each, run one after the other (paraquad, Gmsh, paraquad again). Both meshes "
               "measured by `paraquad quality --region` on the split rings, and by "
               "`tests/tools/check.py` (column check.py). Wall, CPU (user + sys) and peak RSS from "
               "`/usr/bin/time` of the whole process (read, mesh, write).")
    out.append("")
    head = ("| case | mesher | quads | non-quads | wall s | CPU s | quads/s | peak MiB | peak B/quad | "
            "SJ mean | SJ std | SJ min | interior singular | boundary singular | valid | check.py |")
    sep = "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"
    if pairs:
        out += [head, sep]
        for case, p in pairs.items():
            label = f"{case} (`{p['input']}`, h = {p['h']:.4g}, {p['segments']} segments)"
            for r in recs:
                if r.get("case") == case and r["kind"] in ("paraquad", "gmsh"):
                    out.append(row(label, r))
        out.append("")
        notes = []
        for case, r in again.items():
            first = next(x for x in recs if x.get("case") == case and x["kind"] == "paraquad")
            edges = [f"{x['mesher'].split(',')[0]} {x['mesh']['n_boundary_edges']}"
                     for x in recs if x.get("case") == case and x.get("mesh")
                     and x["kind"] in ("paraquad", "gmsh")]
            notes.append(f"{case} {first['wall']:.2f} s then {r['wall']:.2f} s "
                         f"({r['same']} bytes; boundary edges: {', '.join(edges)})")
        if notes:
            out.append("paraquad before and after Gmsh, and each mesh's boundary edges: " +
                       "; ".join(notes) + ".")
            out.append("")
        out.append("Ratios (above 1 favours paraquad; singular vertices: Gmsh's count over "
                   "paraquad's; the SJ columns read paraquad / Gmsh: the side ahead):")
        out.append("")
        out.append("| case | Gmsh setting | wall Gmsh / paraquad | quads/s paraquad / Gmsh | "
                   "CPU Gmsh / paraquad | peak B/quad Gmsh / paraquad | quads Gmsh / paraquad | "
                   "SJ mean | SJ std | SJ min | interior singular Gmsh / paraquad | "
                   "boundary singular Gmsh / paraquad |")
        out.append("|---|---|---:|---:|---:|---:|---:|---|---|---|---:|---:|")
        for case in pairs:
            pq = next(x for x in recs if x.get("case") == case and x["kind"] == "paraquad")
            pm = pq["mesh"]
            for g in (x for x in recs if x.get("case") == case and x["kind"] == "gmsh"):
                gm = g.get("mesh")
                if gm is None or pm is None:
                    why = "stopped: " + g["stopped"].split(";")[0] if g.get("stopped") else "no figures"
                    out.append(f"| {case} | {g['mesher']} | {why} |" + " |" * 9)
                    continue
                pqs, gqs = pm["n_quads"] / pq["wall"], gm["n_quads"] / g["wall"]
                out.append(
                    f"| {case} | {g['mesher']} | {ratio(g['wall'], pq['wall'])} | {ratio(pqs, gqs)} | "
                    f"{ratio(g['cpu'], pq['cpu'])} | "
                    f"{ratio(g['rss_kb'] / gm['n_quads'], pq['rss_kb'] / pm['n_quads'])} | "
                    f"{ratio(gm['n_quads'], pm['n_quads'], 3)} | "
                    f"{ahead(pm['sj_mean'], gm['sj_mean'], True, 4)} | "
                    f"{ahead(pm['sj_std'], gm['sj_std'], False, 4)} | "
                    f"{ahead(pm['sj_min'], gm['sj_min'], True, 3)} | "
                    f"{count_ratio(pm['singularities'], gm['singularities'])} | "
                    f"{count_ratio(pm['singularities_boundary'], gm['singularities_boundary'])} |")
        out.append("")
    for kind, title in (("alone", "paraquad alone (Gmsh not run in this mode; the mesher's own "
                                  "report, which checks the mesh against its prepared boundary, "
                                  "and check.py on the mesh):"),
                        ("pipeline", "The pipeline (partition, parts meshed on every core, merge, "
                                     "relaxation; paraquad only, its own report and check.py):")):
        rows = [r for r in recs if r["kind"] == kind]
        if rows:
            out += [title, "", head, sep] + [row(r["case"], r) for r in rows] + [""]
    print("\n".join(out))


if __name__ == "__main__":
    main()
