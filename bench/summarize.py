#!/usr/bin/python3
"""Markdown tables from ptet_bench's JSON outputs (bench/results/NAME.json), for RESULTS.md.
Every number printed comes from those files; nothing is computed here but ratios and units.

usage: summarize.py RESULT.json...
"""
import json
import sys


def fmt(x, spec):
    if x is None:
        return "-"
    return format(x, spec)


def ratio(a, b):
    if a is None or b is None or b == 0:
        return None
    return a / b


def runs_table(d):
    n = d["tets"]
    out = [f"**{d['label']}**: {n:,} tets, {d['verts']:,} vertices, field `{d['field']}`; "
           f"load average at start {d.get('loadavg_start', '?')}, at end {d.get('loadavg_end', '?')}", ""]
    timed = max((r.get("timed_runs", 1) for r in d["runs"]), default=1)
    if timed > 1:
        out.append(f"Time: median (and range) of {timed} runs per method, the methods taking turns.")
        out.append("")
    out.append("| reduction | method | tets | time ms | peak MB | +MB | peak B/tet | field_rms | field_max | outside "
               "| vol_ratio | hausdorff | nonpos | nonmanifold | self_int | min_dih ° | p01_dih ° | stop |")
    out.append("|" + "---|" * 18)
    for r in d["runs"]:
        red = f"{100 * r['reduction']:.0f} %"
        if not r["ok"]:
            out.append(f"| {red} | {r['method']} | failed: {r.get('error', '')} |" + " |" * 15)
            continue
        time = f"{r['ms']:.0f}"
        if r.get("timed_runs", 1) > 1:
            time += f" ({r['ms_min']:.0f}-{r['ms_max']:.0f})"
        out.append(
            f"| {red} | {r['method']} | {r['tets']:.0f} | {time} | {r['rss_peak_bytes'] / 1e6:.1f} "
            f"| {r['rss_growth_bytes'] / 1e6:.1f} | {r['rss_peak_bytes'] / n:.0f} | {fmt(r['field_rms'], '.3e')} "
            f"| {fmt(r['field_max'], '.3e')} | {fmt(r['outside'], '.4f')} | {fmt(r['vol_ratio'], '.5f')} "
            f"| {fmt(r['hausdorff'], '.3e')} | {fmt(r['nonpos'], '.0f')} | {fmt(r['nonmanifold'], '.0f')} "
            f"| {fmt(r['self_intersections'], '.0f')} | {fmt(r['min_dihedral_deg'], '.2f')} "
            f"| {fmt(r['p01_dihedral_deg'], '.2f')} | {r['stop']} |")
    out.append("")
    rows = []
    reductions = sorted({r["reduction"] for r in d["runs"]})
    for red, method in ((red, m) for red in reductions for m in ("ptet", "ptet fitted", "ptet quadric")):
        v = next((r for r in d["runs"] if r["method"] == "VTK" and r["reduction"] == red and r["ok"]), None)
        p = next((r for r in d["runs"] if r["method"] == method and r["reduction"] == red and r["ok"]), None)
        if not v or not p:
            continue
        rows.append(f"| {100 * red:.0f} % | {method} | {fmt(ratio(p['ms'], v['ms']), '.2f')} "
                    f"| {fmt(ratio(p['rss_peak_bytes'], v['rss_peak_bytes']), '.2f')} "
                    f"| {fmt(ratio(p['field_rms'], v['field_rms']), '.2f')} "
                    f"| {fmt(ratio(p['field_max'], v['field_max']), '.2f')} "
                    f"| {fmt(ratio(p['outside'], v['outside']), '.3f')} "
                    f"| {fmt(ratio(p['hausdorff'], v['hausdorff']), '.2f')} |")
    if rows:
        out.append("Ratios ptet / VTK, same run (below 1: ptet lower):")
        out.append("")
        out.append("| reduction | method | time | peak memory | field_rms | field_max | outside | hausdorff |")
        out.append("|---|---|---|---|---|---|---|---|")
        out.extend(rows)
        out.append("")
    for r in d["runs"]:
        if r.get("levels"):
            out.append(f"ptet, intermediate levels of the {100 * r['reduction']:.0f} % hierarchy "
                       "(extracted from the same run, same figures):")
            out.append("")
            out.append("| tets | field_rms | field_max | outside |")
            out.append("|---|---|---|---|")
            for lv in r["levels"]:
                out.append(f"| {lv['tets']:.0f} | {fmt(lv['field_rms'], '.3e')} | {fmt(lv['field_max'], '.3e')} "
                           f"| {fmt(lv['outside'], '.4f')} |")
            out.append("")
    return out


def archive_table(d):
    out = []
    vtu = d["input_vtu"]
    arch = next((r for r in d["runs"] if r.get("archive_bytes")), None)
    if vtu["ok"]:
        out.append(f"VTK zlib VTU of the input: {vtu['bytes']:,.0f} bytes, written in {vtu['write_ms']:.0f} ms, "
                   f"read in {vtu['read_ms']:.0f} ms.")
    if arch:
        out.append(f"ptet archive, all {d.get('levels_total', 0):,.0f} levels (base: {arch['tets']:.0f} tets): "
                   f"{arch['archive_bytes']:,.0f} bytes, written in {arch['archive_ms']:.0f} ms; "
                   f"archive / VTU = {fmt(ratio(arch['archive_bytes'], vtu['bytes']), '.3f')}.")
    else:
        out.append(f"ptet archive: {d.get('archive_note', 'not measured')}.")
    out.append("")
    if d.get("extraction"):
        out.append("| level | tets | ptet open + extract ms | VTK read zlib VTU ms | ratio | VTU bytes |")
        out.append("|---|---|---|---|---|---|")
        for e in d["extraction"]:
            out.append(f"| {e['level']:.0f} | {e['tets']:.0f} | {e['ptet_ms']:.1f} | {e['vtk_ms']:.1f} "
                       f"| {fmt(ratio(e['ptet_ms'], e['vtk_ms']), '.2f')} | {e['vtu_bytes']:,.0f} |")
        out.append("")
    return out


def scaling_table(all_results, reduction=0.9):
    out = [f"| mesh | input tets | VTK ms | ptet ms | VTK peak MB | ptet peak MB | ptet peak B/tet "
           f"| VTK tets | ptet tets |", "|---|---|---|---|---|---|---|---|---|"]
    for d in all_results:
        v = next((r for r in d["runs"] if r["method"] == "VTK" and r["reduction"] == reduction and r["ok"]), None)
        p = next((r for r in d["runs"] if r["method"] == "ptet" and r["reduction"] == reduction and r["ok"]), None)
        out.append(
            f"| {d['label']} | {d['tets']:,} | {fmt(v and v['ms'], '.0f')} | {fmt(p and p['ms'], '.0f')} "
            f"| {fmt(v and v['rss_peak_bytes'] / 1e6, '.1f')} | {fmt(p and p['rss_peak_bytes'] / 1e6, '.1f')} "
            f"| {fmt(p and p['rss_peak_bytes'] / d['tets'], '.0f')} | {fmt(v and v['tets'], '.0f')} "
            f"| {fmt(p and p['tets'], '.0f')} |")
    out.append("")
    return out


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    results = [json.load(open(path)) for path in sys.argv[1:]]
    lines = ["### Scaling at 90 % reduction", ""] + scaling_table(results)
    for d in results:
        lines += [f"### {d['label']}", ""] + runs_table(d) + ["Archive and extraction:", ""] + archive_table(d)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
