#!/usr/bin/python3
"""Compare ptet_reader.py with `ptet extract`, bit for bit.

For every archive and level: decode with every route (replay, cut where a checkpoint lies above,
auto), check that the routes agree, and compare with the VTU `ptet extract --level k` writes
(levels < K in the archive's order; level K in the input's order, i.e. the reader's "finest").
The reader's integer level K (archive order) is checked by permuting it with the input ids.

Usage: check_against_ptet.py [--ptet PATH] [--scratch DIR] [--quick] [ARCHIVE[:L1,L2,...] ...]
Without archives it builds its own set in the scratch folder (default /tmp/specreader/check).
Exits non-zero on any mismatch.
"""

import argparse
import os
import subprocess
import sys
import time
import zlib

import numpy as np
import meshio

sys.dont_write_bytecode = True  # write nothing next to the reader
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import ptet_reader as pr  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(HERE))
DATA = os.path.join(ROOT, "tests", "data")
PTET = os.path.join(ROOT, "build", "tools", "ptet")

# (name, mesh, simplify options)
ARCHIVES = [
    ("cube-end", "cube", ["--ratio", "0.2"]),
    ("cube-mid-fast", "cube", ["--ratio", "0.2", "--placement", "midpoint", "--fast-levels"]),
    ("cyl-end-cp", "cylinder", ["--ratio", "0.1", "--checkpoints", "0.3,0.6", "--splits-per-chunk", "64"]),
    ("cyl-mid-fast", "cylinder", ["--ratio", "0.1", "--placement", "midpoint", "--fast-levels",
                                  "--splits-per-chunk", "64"]),
    ("cyl-quad-q20", "cylinder", ["--ratio", "0.1", "--placement", "quadric", "--quantize", "20",
                                  "--checkpoints", "0.3,0.6", "--splits-per-chunk", "100"]),
    ("cyl-fit-q12-fast", "cylinder", ["--ratio", "0.2", "--placement", "fitted", "--quantize", "12",
                                      "--fast-levels", "--splits-per-chunk", "50"]),
    ("post-end-fast", "post", ["--ratio", "0.05", "--fast-levels", "--checkpoints", "0.3,0.6",
                               "--splits-per-chunk", "200"]),
    ("post-mid", "post", ["--ratio", "0.05", "--placement", "midpoint", "--splits-per-chunk", "300"]),
    ("torus-quad-fast", "torus", ["--ratio", "0.1", "--placement", "quadric", "--fast-levels",
                                  "--splits-per-chunk", "512"]),
    # meshes made by make_meshes(): cell fields, a float32-valued field, NaN / inf / -0.0 values
    ("cylc-mid-q16-nan", "@cylinder_nan", ["--ratio", "0.1", "--placement", "midpoint", "--quantize", "16",
                                           "--checkpoints", "0.3,0.6", "--splits-per-chunk", "64"]),
    ("cylc-end-fast", "@cylinder_cells", ["--ratio", "0.15", "--fast-levels", "--splits-per-chunk", "40"]),
    ("cyls-shuffled-mid", "@cylinder_shuffled", ["--ratio", "0.1", "--placement", "midpoint",
                                                 "--splits-per-chunk", "100"]),
    ("cube-k0", "cube", ["--ratio", "1"]),  # K = 0: no splits, no chunks
    ("postc-quad-q30-nan-fast", "@post_nan", ["--ratio", "0.05", "--placement", "quadric", "--quantize", "30",
                                              "--fast-levels", "--splits-per-chunk", "500"]),
]
GOLDEN = [f"cube2-{p}-v{v}" for p in ("endpoint", "midpoint") for v in ("1", "2", "3", "4", "5", "5_1", "6")]


def make_meshes(scratch):
    """Test meshes of our own: cell fields (1 and 3 components), a float32-valued point field,
    and a point field with NaN, inf and -0.0 (which must stay lossless under --quantize)."""
    for name in ("cylinder", "post"):
        m = meshio.read(os.path.join(DATA, name + ".vtu"))
        tets = m.cells_dict["tetra"]
        p = m.points
        c = p[tets].mean(axis=1)
        cd = {"density": [np.sin(7 * c[:, 0]) + c[:, 2]],
              "tensor": [np.stack([c[:, 0], c[:, 1] * 2, np.cos(c[:, 2])], axis=1)],
              "ids": [np.arange(len(tets), dtype=np.float64)]}
        pd = dict(m.point_data)
        pd["f32"] = (p[:, 0] * 3).astype(np.float32).astype(np.float64)
        meshio.write(os.path.join(scratch, name + "_cells.vtu"),
                     meshio.Mesh(p, [("tetra", tets)], point_data=pd, cell_data=cd))
        w = p[:, 2].copy()
        w[::37] = np.nan
        w[5::41] = np.inf
        w[7::43] = -0.0
        pd["nanfield"] = w
        meshio.write(os.path.join(scratch, name + "_nan.vtu"),
                     meshio.Mesh(p, [("tetra", tets)], point_data=pd, cell_data=cd))
        if name == "cylinder":
            # random vertex and tet order (as Gmsh writes): section 4 has little to predict
            rng = np.random.default_rng(7)
            vperm = rng.permutation(len(p))
            inv = np.argsort(vperm)
            tperm = rng.permutation(len(tets))
            meshio.write(os.path.join(scratch, name + "_shuffled.vtu"),
                         meshio.Mesh(p[vperm], [("tetra", inv[tets[tperm]])],
                                     point_data={k: np.asarray(v)[vperm] for k, v in pd.items() if k != "nanfield"},
                                     cell_data={k: [np.asarray(v[0])[tperm]] for k, v in cd.items()}))


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed: {r.stderr.strip()}")
    return r


def ptet_level(ptet, archive, k, scratch, fields, cfields):
    """Level k as ptet extract writes it: (rows, tets, cells)."""
    out = os.path.join(scratch, "ref.vtu")
    run([ptet, "extract", archive, "--level", str(k), "-o", out, "-q"])
    m = meshio.read(out)
    cols = [np.asarray(m.points, dtype=np.float64).reshape(-1, 3)]
    n = cols[0].shape[0]
    for name, comp in fields:
        cols.append(np.asarray(m.point_data[name], dtype=np.float64).reshape(n, comp))
    rows = np.hstack(cols)
    tets = np.asarray(m.cells_dict.get("tetra", np.zeros((0, 4))), dtype=np.int64).reshape(-1, 4)
    ccols = []
    for name, comp in cfields:
        blocks = m.cell_data[name]
        ccols.append(np.asarray(blocks[0], dtype=np.float64).reshape(-1, comp))
    cells = np.hstack(ccols) if ccols else np.zeros((tets.shape[0], 0))
    return rows, tets, cells


def read_dump(path):
    """The reader's output file: b"PTETDUMP", 4 int64 counts, rows, corners, cell rows."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"PTETDUMP":
        raise ValueError(f"{path}: bad magic")
    n, t, w, wc = np.frombuffer(data, "<i8", 4, 8)
    pos = 40
    rows = np.frombuffer(data, "<f8", n * w, pos).reshape(n, w)
    pos += 8 * n * w
    tets = np.frombuffer(data, "<i8", t * 4, pos).reshape(t, 4)
    pos += 32 * t
    cells = np.frombuffer(data, "<f8", t * wc, pos).reshape(t, wc)
    pos += 8 * t * wc
    if pos != len(data):
        raise ValueError(f"{path}: {len(data) - pos} trailing bytes")
    return rows, tets, cells


def check_cli(path, level, route, expected, scratch, log):
    """Run the command line once and compare its dump with the library's result."""
    out = os.path.join(scratch, "cli.dump")
    r = subprocess.run([sys.executable, os.path.join(HERE, "ptet_reader.py"), path, str(level), out,
                        "--route", route], capture_output=True, text=True)
    if r.returncode or not same_level(read_dump(out), expected):
        log(f"  MISMATCH command line {level} --route {route}: rc {r.returncode} {r.stderr.strip()}")
        return 1
    return 0


def same(a, b):
    """Bit-for-bit equality (float64 compared as bit patterns)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return False
    if a.dtype.kind == "f":
        return np.array_equal(a.astype("<f8").view("<i8"), b.astype("<f8").view("<i8"))
    return np.array_equal(a, b)


def same_level(x, y):
    return all(same(p, q) for p, q in zip(x, y))


def describe(x, y):
    out = []
    for name, p, q in zip(("rows", "tets", "cells"), x, y):
        p, q = np.asarray(p), np.asarray(q)
        if p.shape != q.shape:
            out.append(f"{name} shape {p.shape} vs {q.shape}")
        elif not same(p, q):
            bad = np.argwhere(p.view("<i8") != q.view("<i8")) if p.dtype.kind == "f" else np.argwhere(p != q)
            out.append(f"{name} differ at {len(bad)} entries, first {bad[0].tolist()}: "
                       f"{p[tuple(bad[0])]} vs {q[tuple(bad[0])]}")
    return "; ".join(out)


def choose_levels(a, quick):
    K = a.K
    cps = a._checkpoints()
    ls = {0, 1, K // 2, K - 1, K}
    if not quick:
        ls |= {2, K // 4, 3 * K // 4}
        for L in cps:
            ls |= {L - 1, L, L + 1}
        nch = len(a.chunk_rows)
        for c in {1, 2, nch // 2, nch - 1}:  # some chunk boundaries, and a split inside
            if 0 < c < nch:
                ls |= {c * a.S, c * a.S + 1}
    return sorted(x for x in ls if 0 <= x <= K)


def check_archive(path, levels, ptet, scratch, quick, log):
    failures = 0
    a = pr.Archive(path)
    K = a.K
    if levels is None:
        levels = choose_levels(a, quick)
    cps = a._checkpoints()
    fin = {}
    for route in ("auto", "replay") + (("cut",) if a.has_finest else ()):
        fin[route] = pr.Archive(path).finest_input_order(route)
    for route in fin:
        if not same_level(fin[route], fin["auto"]):
            log(f"  MISMATCH finest route {route} vs auto: {describe(fin[route], fin['auto'])}")
            failures += 1
    cuttable = [k for k in levels if any(L > k for L in cps) or (k == K and a.has_finest)]
    # each route decodes all its levels in one pass from a fresh Archive (snapshots, see levels())
    by_route = {"auto": pr.Archive(path).levels(levels, "auto"),
                "replay": pr.Archive(path).levels(levels, "replay"),
                "cut": pr.Archive(path).levels(cuttable, "cut")}
    checked = []
    for k in levels:
        routes = ["auto", "replay"] + (["cut"] if k in cuttable else [])
        res = {r: by_route[r][k] for r in routes}
        for route in routes[1:]:
            if not same_level(res[route], res["auto"]):
                log(f"  MISMATCH level {k} route {route} vs auto: {describe(res[route], res['auto'])}")
                failures += 1
        ref = ptet_level(ptet, path, k, scratch, a.point_fields, a.cell_fields)
        mine = res["auto"]
        if k == K:
            # ptet writes the last level in the input's order: compare with "finest", and the
            # integer level K permuted by the input ids
            if not same_level(fin["auto"], ref):
                log(f"  MISMATCH finest vs ptet level {K}: {describe(fin['auto'], ref)}")
                failures += 1
            it, iv = perm_ids(path)
            rows, tets, cells = mine
            prow = np.empty_like(rows)
            prow[iv] = rows
            ptets = np.empty_like(tets)
            ptets[it] = iv[tets]
            pcells = np.empty_like(cells)
            pcells[it] = cells
            mine = (prow, ptets, pcells)
        if not same_level(mine, ref):
            log(f"  MISMATCH level {k}: {describe(mine, ref)}")
            failures += 1
        checked.append(f"{k}[{','.join(routes)}]")
    # the command line, once per archive: the finest level (input order), or a cut / auto level
    cli = [("finest", "auto", fin["auto"])]
    if cuttable and cuttable[0] != K:
        cli.append((cuttable[len(cuttable) // 2], "cut", by_route["cut"][cuttable[len(cuttable) // 2]]))
    lv, route, exp = cli[zlib.crc32(path.encode()) % len(cli)] if not quick else cli[-1]
    failures += check_cli(path, lv, route, exp, scratch, log)
    checked.append(f"cli:{lv}[{route}]")
    log(f"  K={K} checkpoints={a.cp_levels} finest={'yes' if a.has_finest else 'no'}; "
        f"levels {' '.join(checked)} + finest[{','.join(fin)}]: "
        f"{'OK' if not failures else str(failures) + ' FAILURES'}")
    return failures


def perm_ids(path):
    """Input ids (tet, vertex) of the archive: from the tables, else from a replay."""
    it, iv = pr.Archive(path).input_ids()
    return np.array(it, dtype=np.int64), np.array(iv, dtype=np.int64)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ptet", default=PTET)
    ap.add_argument("--scratch", default="/tmp/specreader/check")
    ap.add_argument("--quick", action="store_true", help="fewer levels per archive")
    ap.add_argument("archives", nargs="*", help="ARCHIVE or ARCHIVE:L1,L2,...")
    args = ap.parse_args()
    os.makedirs(args.scratch, exist_ok=True)
    t0 = time.time()
    items = []
    if args.archives:
        for s in args.archives:
            if ":" in s and s.rsplit(":", 1)[1].replace(",", "").isdigit():
                p, ls = s.rsplit(":", 1)
                items.append((p, [int(x) for x in ls.split(",")]))
            else:
                items.append((s, None))
    else:
        make_meshes(args.scratch)
        for name, mesh, opts in ARCHIVES:
            out = os.path.join(args.scratch, name + ".ptet.h5")
            src = (os.path.join(args.scratch, mesh[1:] + ".vtu") if mesh.startswith("@")
                   else os.path.join(DATA, mesh + ".vtu"))
            run([args.ptet, "simplify", src, "-o", out, "-q"] + opts)
            items.append((out, None))
        for g in GOLDEN:
            items.append((os.path.join(DATA, "golden", g + ".ptet.h5"), None))
    failures = 0
    for path, levels in items:
        print(path, flush=True)
        t1 = time.time()
        try:
            failures += check_archive(path, levels, args.ptet, args.scratch, args.quick,
                                      lambda s: print(s, flush=True))
        except pr.PtetError as e:
            print(f"  ERROR {e}")
            failures += 1
        print(f"  {time.time() - t1:.1f} s", flush=True)
    print(f"{len(items)} archives, {failures} failures, {time.time() - t0:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
