"""Runs islets and its peers side by side on the same inputs and writes the tables.

Driven by run.sh (which builds everything first); standard library only.
Each peer runs in its own process per input (so its peak memory is its own), reads the
same ISLB0001 input file before its timed region, runs REPS times and prints one JSON
object; the median is reported.
"""
import argparse
import datetime
import json
import os
import platform
import shlex
import signal
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TARGET = os.path.join(HERE, "target")
INPUTS = os.path.join(TARGET, "inputs")
BIN = os.path.join(TARGET, "release", "islets-bench")
CGAL = os.path.join(TARGET, "cgal_cdt")
TRIANGLE_C = os.path.join(TARGET, "triangle_peer")
VENV_PY = os.path.join(HERE, "venv", "bin", "python")
GSHHG_FILES = ["baltic_islands_l", "australia_l", "africa_l", "world_c", "north_america_l"]
SEED = 1
# Bump when a generator changes, so cached inputs are rebuilt.
GEN_VERSION = 1

PEERS = ["islets", "islets_threads", "islets_into", "cgal", "triangle_c", "triangle", "spade", "cdt"]
# The threads of the islets_threads peer (islets-bench's THREADS); every other peer runs
# on one (islets and islets_into with `Options::threads` 1).
THREADS = 2
PEER_TITLE = {
    "islets": "islets",
    "islets_threads": f"islets ({THREADS} threads)",
    "islets_into": "islets (no-alloc)",
    "cgal": "CGAL 5.5",
    "triangle_c": "Triangle (C)",
    "triangle": "Triangle (PyPI)",
    "cdt_refine": "CDT (pythoncdt)",
    "spade": "spade",
    "cdt": "cdt",
}


def log(*a):
    print(*a, file=sys.stderr, flush=True)


def gshhg_dir():
    """The corpus' GSHHG folder: $ISLETS_DATA/gshhg_basemap, else tests/data/gshhg_basemap."""
    data = os.environ.get("ISLETS_DATA") or os.path.join(ROOT, "tests", "data")
    return os.path.join(data, "gshhg_basemap")


class Spec:
    def __init__(self, name, gen_args, group, **meta):
        self.name, self.gen_args, self.group, self.meta = name, gen_args, group, meta
        self.path = os.path.join(INPUTS, f"{name}.v{GEN_VERSION}.islb")

    def ensure(self):
        if not os.path.exists(self.path):
            os.makedirs(INPUTS, exist_ok=True)
            subprocess.run([BIN, "gen", *self.gen_args, self.path], check=True, stderr=subprocess.DEVNULL)
        return self.path


def random_spec(n, k, group="matrix"):
    return Spec(f"rand_n{n}_k{k}", ["random", str(n), str(k), str(SEED)], group, n=n, k=k)


def matrix_specs(quick):
    sizes = [10_000, 100_000] if quick else [10_000, 100_000, 1_000_000, 4_000_000]
    specs = [random_spec(n, k) for n in sizes for k in (10, 1_000, 10_000)]
    g = gshhg_dir()
    for f in GSHHG_FILES:
        p = os.path.join(g, f + ".poly")
        if os.path.exists(p):
            specs.append(Spec(f"gshhg_{f}", ["poly", p], "gshhg", poly=f))
    n = 100_000 if quick else 1_000_000
    specs.append(Spec(f"lake_n{n}", ["lake", str(n), str(SEED)], "lake", n=n))
    k = 1_000 if quick else 10_000
    specs.append(Spec(f"crossings_n{n}_k{k}", ["crossings", str(n), str(k), str(SEED)], "crossings", n=n, k=k))
    m = 300 if quick else 1000
    specs.append(Spec(f"lattice_{m}x{m}", ["lattice", str(m)], "lattice", m=m))
    return specs


# The refinement rows (issue #13): Triangle `pq30` against islets' Quality::angle(30.0),
# with each placement (`islets::Placement`): the off-centers (Triangle's), the petal's points,
# and the farthest of the usual point and five of the petal's (the default).
REFINE_PEERS = ["islets_refine", "islets_refine_petal", "islets_refine_farthest"]
REFINE_GSHHG = ["africa_l", "australia_l", "north_america_l", "baltic_islands_l"]
REFINE_LAKES = (20_000, 300)
# Lakes crowding a concave shore (issue #27): points, lakes.
REFINE_SHORE = (3_000, 300)
REFINE_BOUND = 30.0


def refine_specs(quick):
    """The same rows in quick and full mode: they take seconds."""
    specs = []
    g = gshhg_dir()
    for f in REFINE_GSHHG:
        p = os.path.join(g, f + ".poly")
        if os.path.exists(p):
            specs.append(Spec(f"refine_{f}", ["poly", p], "refine", poly=f))
    n, k = REFINE_LAKES
    specs.append(Spec(f"refine_lakes_n{n}_k{k}", ["lakes", str(n), str(k), str(SEED)], "refine", n=n, k=k))
    n, k = REFINE_SHORE
    specs.append(Spec(f"refine_shore_n{n}_k{k}", ["shore", str(n), str(k), str(SEED)], "refine", n=n, k=k))
    return specs


def table1_specs(quick):
    sizes = [10_000, 100_000] if quick else [10_000, 100_000, 1_000_000]
    return [random_spec(n, k, "table1") for n in sizes for k in (2, 3, 4, 5, 100, 1_000, 10_000)]


def peer_cmd(peer, path, reps):
    if peer == "cgal":
        return [CGAL, path, str(reps)]
    if peer == "triangle_c":
        return [TRIANGLE_C, path, str(reps)]
    if peer == "triangle":
        return [VENV_PY, os.path.join(HERE, "peer_triangle.py"), path, str(reps)]
    return [BIN, "run", peer, path, str(reps)]


def run_json(cmd, timeout):
    """Runs cmd; returns (parsed JSON or None, error string or None)."""
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, f"timeout>{timeout:g}s"
    if p.returncode != 0:
        if p.returncode < 0:
            try:
                return None, signal.Signals(-p.returncode).name
            except ValueError:
                return None, f"signal {-p.returncode}"
        lines = p.stderr.strip().splitlines()
        msg = next((lines[i + 1] if i + 1 < len(lines) else l for i, l in enumerate(lines) if "panicked at" in l),
                   None) or next((l for l in reversed(lines) if l.startswith("error")), None) or \
            (lines[-1] if lines else f"exit {p.returncode}")
        return None, ("panic: " if any("panicked at" in l for l in lines) else "") + msg.strip()[:100]
    try:
        out = json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        return None, "no JSON output"
    out["wall_s"] = time.monotonic() - t0
    return out, None


def rounds_for(points, args):
    """How many times the whole row of peers runs, one process per peer each time: the
    machine's speed drifts between seconds-long states (this one has run the same call at
    8.5 and at 12.7 ms in one process), so each peer's runs are spread over the row's
    rounds rather than taken back to back. Two rounds up to 2M points (1e6 points, the
    issues' yardstick), one above (tens of seconds per process there)."""
    if args.rounds:
        return args.rounds
    if points > 2_000_000:
        return 1
    return 2 if args.quick or points > 300_000 else 3


def pooled(before, out):
    """A peer's result over the rounds so far: `out` (the latest process) with every
    round's times and their median; the memory figures stay the first process's (peak
    and base of one process belong together)."""
    out["first_ms"] = out["times_ms"][:1]
    if before and "times_ms" in before:
        out["first_ms"] = before["first_ms"] + out["first_ms"]
        out["times_ms"] = before["times_ms"] + out["times_ms"]
        for k in ("rss_peak_kb", "rss_base_kb"):
            out[k] = before[k]
        out["wall_s"] = max(before["wall_s"], out["wall_s"])
    out["median_ms"] = statistics.median(out["times_ms"])
    out["first_median_ms"] = statistics.median(out["first_ms"])
    return out


def reps_for(points, args):
    """Runs per process: 15 up to 20k points (calls of a few milliseconds, whose first
    few in a process pay for the allocator's fresh pages: the median is of the calls
    after them, and the first calls have their own median, `first_median_ms`), 5 up to
    300k, 3 above; 3 in quick mode."""
    if args.reps:
        return args.reps
    if args.quick or points > 300_000:
        return 3
    return 15 if points <= SMALL_POINTS else 5


# Inputs up to this many points get 15 runs per process (`reps_for`).
SMALL_POINTS = 20_000


# Peers run here on rings only: their domain floods take every constraint for a boundary.
NO_BREAKLINES = {"spade", "cdt"}


def skip_reason(peer, row, args):
    if peer in args.skip_peers:
        return "skipped"
    if row["group"] == "crossings" and peer in NO_BREAKLINES:
        return "not run"
    # The no-alloc and threads peers run the same code: after a hang, do not wait for it again.
    if peer in ("islets_into", "islets_threads") and str(row["peers"].get("islets", {}).get("error", "")).startswith("timeout"):
        return "skipped (islets timed out)"
    return None


def fmt_ms(x):
    if x is None:
        return "—"
    if x < 10:
        return f"{x:.2f}"
    if x < 100:
        return f"{x:.1f}"
    return f"{x:.0f}"


def fmt_ratio(x):
    return f"{x:.2f}x" if x < 10 else f"{x:.1f}x"


def mb(kb):
    return kb / 1024.0


def machine_info():
    def sh(cmd):
        try:
            return subprocess.run(cmd, shell=True, capture_output=True, text=True).stdout.strip()
        except OSError:
            return ""
    model = sh("lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1")
    mem_kb = sh("sed -n 's/^MemTotal:[[:space:]]*\\([0-9]*\\).*/\\1/p' /proc/meminfo")
    mem = f"{int(mem_kb) / 1024 / 1024:.1f} GiB" if mem_kb.isdigit() else "?"
    return {
        "nproc": sh("nproc"),
        "cpu": model,
        "memory": mem,
        "os": sh(". /etc/os-release && echo $PRETTY_NAME") or platform.platform(),
        "rustc": sh("rustc --version"),
        "gxx": sh("g++ --version | head -1"),
        "cgal": sh("dpkg-query -W -f='${Version}' libcgal-dev"),
        "triangle": sh(f"{shlex.quote(VENV_PY)} -m pip show triangle 2>/dev/null | sed -n 's/^Version: //p'"),
        "numpy": sh(f"{shlex.quote(VENV_PY)} -c 'import numpy; print(numpy.__version__)'"),
        "pythoncdt": sh(f"{shlex.quote(VENV_PY)} -m pip show pythoncdt 2>/dev/null | sed -n 's/^Version: //p'"),
        "gcc": sh("gcc --version | head -1"),
        "crates": sh(f"grep -A1 -E '^name = \"(spade|cdt)\"' {shlex.quote(os.path.join(HERE, 'Cargo.lock'))} | "
                     "sed -n 's/^name = \"\\(.*\\)\"/\\1/p;s/^version = \"\\(.*\\)\"/\\1/p' | paste -sd' '"),
        "islets_commit": sh(f"git -C {shlex.quote(ROOT)} log -1 --format='%h %cs %s'"),
        "core_commit": sh(f"git -C {shlex.quote(ROOT)} log -1 --format='%h' -- src"),
        "loadavg": sh("cut -d' ' -f1-3 /proc/loadavg"),
    }


def run_matrix(specs, args):
    rows = []
    for spec in specs:
        path = spec.ensure()
        with open(path, "rb") as f:
            f.seek(8)
            points = int.from_bytes(f.read(8), "little")
            rings = int.from_bytes(f.read(8), "little")
        row = {"spec": spec.name, "group": spec.group, "meta": spec.meta, "peers": {},
               "points": points, "rings": rings}
        # islets runs last, with a timeout scaled from the peers' wall times on this
        # input, so a hang in the core costs seconds, not the full --timeout.
        order = [p for p in args.peers if not p.startswith("islets")] + \
                [p for p in args.peers if p.startswith("islets")]
        for rnd in range(rounds_for(points, args)):
            for peer in order:
                if rnd and "error" in row["peers"].get(peer, {}):
                    continue
                timeout = args.timeout
                walls = [v["wall_s"] for v in row["peers"].values() if "wall_s" in v]
                if peer.startswith("islets") and walls:
                    timeout = min(args.timeout, max(args.min_timeout, 10 * max(walls)))
                why = skip_reason(peer, row, args)
                if why:
                    row["peers"][peer] = {"error": why}
                    continue
                reps = reps_for(points, args)
                out, err = run_json(peer_cmd(peer, path, reps), timeout)
                if err:
                    log(f"  {spec.name:28} {peer:12} ERROR {err}")
                    row["peers"][peer] = {"error": err}
                    continue
                out = pooled(row["peers"].get(peer), out)
                row["peers"][peer] = out
                log(f"  {spec.name:28} {peer:12} {out['median_ms']:10.2f} ms  T={out['triangles']}  "
                    f"peak={mb(out['rss_peak_kb']):.0f} MB  ({out['wall_s']:.1f} s)")
        rows.append(row)
    return rows


def run_refine(specs, args):
    """Triangle `pq30Q` (peer_triangle.py ... q30) and islets_refine on each input, then the
    quality of both meshes by the same function (peer_triangle.py's `quality`)."""
    rows = []
    for spec in specs:
        path = spec.ensure()
        with open(path, "rb") as f:
            f.seek(8)
            points, rings, ring_indices, seeds = (int.from_bytes(f.read(8), "little") for _ in range(4))
        row = {"spec": spec.name, "group": spec.group, "meta": spec.meta, "peers": {},
               "points": points, "rings": rings, "segments": ring_indices, "seeds": seeds}
        reps = reps_for(points, args)
        for rnd in range(rounds_for(points, args)):
            if rnd and "error" in row["peers"]["triangle"]:
                break
            out, err = run_json([VENV_PY, os.path.join(HERE, "peer_triangle.py"), path, str(reps),
                                 f"q{REFINE_BOUND:g}"], args.timeout)
            if err:
                log(f"  {spec.name:28} {'triangle':14} ERROR {err}")
                out = {"error": err}
            else:
                out = pooled(row["peers"].get("triangle"), out)
                log(f"  {spec.name:28} {'triangle':14} {out['median_ms']:10.2f} ms  T={out['triangles']}  "
                    f"steiner={out['steiner']}  below={out['below']}  min={out['min_angle']:.3g}")
            row["peers"]["triangle"] = out
            for peer in REFINE_OTHER_PEERS:
                if rnd and ("error" in row["peers"][peer] or (args.quick and peer in REFINE_QUICK_ONCE)):
                    continue
                n = 1 if args.quick and peer in REFINE_QUICK_ONCE else reps
                row["peers"][peer] = run_refine_peer(spec, path, n, peer, args, row["peers"].get(peer))
            # islets runs after them, with the matrix's timeout rule; every placement.
            timeout = args.timeout
            if "wall_s" in out:
                timeout = min(args.timeout, max(args.min_timeout, 10 * out["wall_s"]))
            for peer in REFINE_PEERS:
                if rnd and "error" in row["peers"][peer]:
                    continue
                row["peers"][peer] = run_islets_refine(spec, path, reps, timeout, row, peer, args,
                                                       row["peers"].get(peer))
        rows.append(row)
    return rows


# The other refinement peers, run after Triangle (PyPI) in each round: Triangle's C library
# with `pq30zQ` (triangle_peer.c, its mesh measured by peer_triangle.py like islets'), and
# artem-ogre/CDT's `refine_triangles` through PyPI `pythoncdt` (peer_cdt_refine.py).
REFINE_OTHER_PEERS = ["triangle_c", "cdt_refine"]
# Peers that run one call in the first round only in --quick mode: CDT's refinement takes
# seconds where the others take milliseconds (4 s on africa_l, 26 s on north_america_l).
REFINE_QUICK_ONCE = {"cdt_refine"}
# The Triangle the refinement tables compare islets with: the C library, at its best.
REFINE_REF = "triangle_c"


def run_refine_peer(spec, path, reps, peer, args, before=None):
    """One of REFINE_OTHER_PEERS on one input, with the quality of its last mesh by
    peer_triangle.py's `quality`; `before` is its result from the earlier rounds (`pooled`)."""
    q = f"q{REFINE_BOUND:g}"
    mesh = None
    if peer == "triangle_c":
        mesh = os.path.join(INPUTS, spec.name + ".tri.islm")
        out, err = run_json([TRIANGLE_C, path, str(reps), q, mesh], args.timeout)
        if not err:
            m, err = run_json([VENV_PY, os.path.join(HERE, "peer_triangle.py"), "measure", mesh], args.timeout)
            if not err:
                m.pop("wall_s", None)
                out.update({k: v for k, v in m.items() if k not in ("mesh", "triangles", "vertices")})
    else:
        out, err = run_json([VENV_PY, os.path.join(HERE, "peer_cdt_refine.py"), path, str(reps), q], args.timeout)
    if mesh and os.path.exists(mesh):
        os.remove(mesh)
    if err:
        log(f"  {spec.name:28} {peer:14} ERROR {err}")
        return {"error": err}
    out = pooled(before, out)
    log(f"  {spec.name:28} {peer:14} {out['median_ms']:10.2f} ms  T={out['triangles']}  "
        f"steiner={out['steiner']}  below={out['below']}  min={out['min_angle']:.3g}")
    return out


def run_islets_refine(spec, path, reps, timeout, row, peer, args, before=None):
    """One islets refinement peer (`islets_refine`, `islets_refine_petal`,
    `islets_refine_farthest`) on one input: its run, then the measures of its last mesh by
    peer_triangle.py's `quality`; `before` is its result from the earlier rounds (`pooled`)."""
    mesh = os.path.join(INPUTS, spec.name + ".islm")
    out, err = run_json([BIN, "run", peer, path, str(reps), mesh], timeout)
    if not err:
        q, err = run_json([VENV_PY, os.path.join(HERE, "peer_triangle.py"), "measure", mesh], args.timeout)
        if not err:
            if q["triangles"] != out["triangles"]:
                err = f"mesh file has {q['triangles']} triangles, the run {out['triangles']}"
            q.pop("wall_s", None)
            out.update({k: v for k, v in q.items() if k not in ("mesh", "triangles")})
    if os.path.exists(mesh):
        os.remove(mesh)
    if err:
        log(f"  {spec.name:28} {peer:22} ERROR {err}")
        out = {"error": err}
    else:
        out = pooled(before, out)
        tri = row["peers"]["triangle"]
        if "area" in tri:
            out["area_rel_diff"] = abs(out["area"] - tri["area"]) / abs(tri["area"])
        log(f"  {spec.name:28} {peer:22} {out['median_ms']:10.2f} ms  T={out['triangles']}  "
            f"steiner={out['steiner']:.0f}  below={out['below']}  min={out['min_angle']:.3g}  "
            f"left input/budget/unsplit={out['left_input_angle']:.0f}/{out['left_budget']:.0f}/"
            f"{out['left_unsplit']:.0f}  area rel diff={out.get('area_rel_diff', float('nan')):.2g}")
    return out


def run_table1(specs, args):
    rows = []
    for spec in specs:
        path = spec.ensure()
        n, k = spec.meta["n"], spec.meta["k"]
        # The mesh has the islets' vertices too (8- to 16-gons: 12 on average), which
        # outnumber the scattered points when k is large (130 064 vertices for 1e4 points
        # and 1e4 islets).
        v = n + 12 * k
        # The centroid method costs ~ triangles x islets bbox tests: one run when big.
        reps = args.reps or (1 if 2 * v * k > 2e9 else 3)
        # Generous against a rough cost model (two triangulations of ~5 us a point, and
        # ~1 ns per bbox test), so a hang in the core does not cost the full --timeout.
        guess = reps * (5e-6 * v + 2e-9 * 2 * v * k)
        timeout = min(args.timeout, max(args.min_timeout, 10 * guess))
        out, err = run_json([BIN, "table1", path, str(reps)], timeout)
        if err:
            log(f"  table1 {spec.name:24} ERROR {err}")
            rows.append({"spec": spec.name, "meta": spec.meta, "error": err})
            continue
        out.update(spec=spec.name, meta=spec.meta)
        log(f"  table1 {spec.name:24} search {out['islets_to_done_ms']:.2f} ms  centroid {out['centroid_ms']:.1f} ms")
        rows.append(out)
    return rows


def matrix_tables(rows, peers):
    lines = []
    head = ["input", "points", "rings", "T (islets)"] + [PEER_TITLE[p] + " ms" for p in peers] + ["same_T"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    notes = []
    for r in rows:
        ps = r["peers"]
        isl = ps.get("islets", {})
        base = isl.get("median_ms")
        t_isl = isl.get("triangles")
        t_cgal = ps.get("cgal", {}).get("triangles")
        cells = [r["spec"], str(r["points"]), rings_count(r), str(t_isl) if t_isl is not None else "—"]
        for p in peers:
            v = ps.get(p, {})
            if "error" in v or "median_ms" not in v:
                cells.append(v.get("error", "—"))
                continue
            c = fmt_ms(v["median_ms"])
            if p != "islets" and base:
                c += f" ({fmt_ratio(v['median_ms'] / base)})"
            if t_cgal is not None and v["triangles"] != t_cgal:
                c += " T≠"
                notes.append(f"{r['spec']}: {PEER_TITLE[p]} gives T = {v['triangles']}, CGAL {t_cgal}")
            cells.append(c)
        if t_isl is None or t_cgal is None:
            same = "—"
        else:
            same = "yes" if t_isl == t_cgal else f"NO ({t_isl} vs {t_cgal})"
        cells.append(same)
        lines.append("| " + " | ".join(cells) + " |")
    return lines, notes


def fastest_peer_lines(rows):
    """For each rand row: the fastest peer other than islets' own whose triangle count is
    CGAL's, and islets' margin over it on one thread and on THREADS (its time over islets')."""
    out = []
    for r in rows:
        if r["group"] != "matrix":
            continue
        ps = r["peers"]
        t_cgal = ps.get("cgal", {}).get("triangles")
        times = [(v["median_ms"], p) for p, v in ps.items()
                 if not p.startswith("islets") and "median_ms" in v and v["triangles"] == t_cgal]
        if not times:
            continue
        ms, p = min(times)
        margins = [f"{fmt_ratio(ms / ps[i]['median_ms'])} ({PEER_TITLE[i]}, {fmt_ms(ps[i]['median_ms'])} ms)"
                   for i in ("islets", "islets_threads") if "median_ms" in ps.get(i, {})]
        out.append(f"{r['spec']}: {PEER_TITLE[p]}, {fmt_ms(ms)} ms; islets' margin over it "
                   + (", ".join(margins) if margins else "—"))
    return out


def rings_count(r):
    if r["group"] == "matrix":
        return f"1+{r['meta']['k']}"
    if r["group"] == "crossings":
        return f"1, {r['meta']['k']} breaklines"
    return str(r["rings"])


def added_points(r):
    """Points each peer added at crossings: (title, count) where the peer reports it."""
    out = []
    pts = r.get("points", 0)
    for p, v in r["peers"].items():
        if "triangles" not in v:
            continue
        if "steiner" in v:
            out.append((PEER_TITLE[p], int(v["steiner"])))
        elif "vertices" in v:
            out.append((PEER_TITLE[p], v["vertices"] - pts))
        elif "vertices_out" in v:
            out.append((PEER_TITLE[p], v["vertices_out"] - pts))
    return out


def memory_table(rows, peers):
    head = ["input", "points", "islets workspace B/pt"] + [PEER_TITLE[p] + " peak−base MB" for p in peers]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        ps = r["peers"]
        isl = ps.get("islets", {})
        pts = r.get("points") or 1
        ws = isl.get("workspace_bytes")
        base = (isl["rss_peak_kb"] - isl["rss_base_kb"]) if "rss_peak_kb" in isl else None
        cells = [r["spec"], str(r.get("points", "?")), f"{ws / pts:.0f}" if ws else "—"]
        for p in peers:
            v = ps.get(p, {})
            if "rss_peak_kb" not in v:
                cells.append("—")
                continue
            d = v["rss_peak_kb"] - v["rss_base_kb"]
            c = f"{mb(d):.1f}"
            if p != "islets" and base:
                c += f" ({fmt_ratio(d / base)})"
            cells.append(c)
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def table1_table(rows):
    head = ["scattered points", "islets", "V", "T (land)", "islet triangles",
            "CDT ms (to Phase::Islets)", "islet search ms (Islets→Output)", "centroid PIP ms",
            "centroid / search", "search + output ms (Islets→Done)", "islets total ms", "CDT + centroid ms",
            "same islet triangles"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        m = r["meta"]
        if "error" in r:
            lines.append(f"| {m['n']} | {m['k']} | — | — | — | {r['error']} |" + " — |" * 6)
            continue
        s, c, cdt = r["search_ms"], r["centroid_ms"], r.get("cdt_ms")
        agree = "yes" if r["islet_triangles"] == r["centroid_islet_triangles"] else \
            f"NO ({r['islet_triangles']} vs {r['centroid_islet_triangles']})"
        lines.append("| " + " | ".join([
            str(m["n"]), str(m["k"]), str(r["points"]), str(r["triangles"]), str(r["islet_triangles"]),
            fmt_ms(cdt), fmt_ms(s), fmt_ms(c), fmt_ratio(c / s) if s else "—",
            fmt_ms(r["islets_to_done_ms"]), fmt_ms(r["total_ms"]), fmt_ms(cdt + c) if cdt is not None else "—", agree]) + " |")
    return lines


def run_notes(rows, peers):
    notes = []
    try:
        manifest = json.load(open(os.path.join(gshhg_dir(), "manifest.json")))
    except (OSError, ValueError):
        manifest = {}
    checked = []
    for r in rows:
        if r["group"] != "gshhg":
            continue
        want = manifest.get(r["meta"]["poly"], {}).get("expected_triangles")
        got = {p: v["triangles"] for p, v in r["peers"].items() if "triangles" in v}
        if want is None:
            continue
        wrong = [f"{PEER_TITLE[p]} {t}" for p, t in got.items() if t != want]
        checked.append(f"{r['spec']} (T = {want})" + (f": differs for {', '.join(wrong)}" if wrong else ""))
    if checked:
        notes.append("GSHHG: the manifest's expected triangle count `V + 2H - 2C`, checked for every peer: "
                     + "; ".join(checked) + ".")
    if any(r["group"] == "gshhg" and r["peers"].get("cdt", {}).get("triangles") not in
           (None, r["peers"].get("cgal", {}).get("triangles")) for r in rows):
        notes.append("The `cdt` crate removes holes with its own odd-even flood from one hull edge; on the GSHHG "
                     "inputs with islands in lakes its count differs from CGAL's and from the manifest's "
                     "expected count, so its times there are for a different (wrong) domain.")
    for r in rows:
        if r["group"] == "crossings":
            added = ", ".join(f"{t} {c}" for t, c in added_points(r))
            att = r["peers"].get("islets", {}).get("attempts")
            if att and att > 1:
                added += (f"; `islets::triangulate` ran its pipeline {att:.0f} times in each call (counted in one "
                          "more, untimed call: its first room for added points, 256 + polyline entries / 16, ran "
                          "out, and each run out starts again with four times more), the no-alloc path once")
            notes.append(f"{r['spec']}: points added where breaklines cross: {added or '—'}. CGAL here is "
                         "`Constrained_Delaunay_triangulation_2<Epick, Tds, Exact_predicates_tag>` (exact predicates, "
                         "each crossing point constructed in doubles), with the breaklines inserted after the ring "
                         "edges and the ring edges marked so that `mark_domains` changes the level only across "
                         "them; Triangle gets every breakline segment with `-p`, which inserts a vertex at each "
                         "crossing; islets resolves crossings by default (`Crossings::Resolve`), and its no-alloc "
                         "path gets a Steiner capacity of exactly what this input needs (found by one untimed "
                         "run). spade and cdt are not run here: the floods written for them take every constraint "
                         "edge for a region boundary.")
    if "islets_threads" in peers:
        notes.append(threads_note(rows))
    errors = [f"{r['spec']} / {PEER_TITLE[p]}: {v['error']}" for r in rows for p, v in r["peers"].items()
              if "error" in v and v["error"] != "not run"]
    if errors:
        notes.append("Runs that did not finish (timeouts are per process; islets runs last, with a timeout of "
                     "10x the slowest peer's wall time on that input): " + "; ".join(errors) + ".")
    big = [r for r in rows if r.get("points", 0) >= 4_000_000]
    if big:
        ran = sorted({PEER_TITLE[p] for r in big for p, v in r["peers"].items() if "triangles" in v})
        notes.append(f"4e6 points: every peer was run ({', '.join(ran)} finished), 3 runs each; nothing was "
                     "limited for memory (the largest peak is in the memory table).")
    notes.append("Triangle (C) is Triangle 1.6's C library built from source with `-O3` and called directly "
                 "(`triangle_peer.c`, `triangulate(\"pzQ\", ...)` with the hole seeds); Triangle (PyPI) is the "
                 "same library through PyPI `triangle`, its time including the wrapper's copies between numpy "
                 "and Triangle's C arrays (in and out), which are part of its call. Each peer's configuration "
                 "is in benches/README.md.")
    notes.append("CGAL inserts the points by its range insert of (point, index) pairs (spatial sort), then each "
                 "ring edge by `insert_constraint` on vertex handles (`No_constraint_intersection_tag` on rings "
                 "only, `Exact_predicates_tag` with breaklines), then marks domains by nesting parity as its "
                 "polygon_triangulation example does, in one flood over `std::vector` stacks. spade uses "
                 "`bulk_load_cdt` and a nesting-parity flood written here (spade has none).")
    return notes


def threads_note(rows):
    """The `threads` note: what the islets (N threads) column is, and the threads that ran
    (`Summary::threads`, which islets-bench reports as `threads`) row by row."""
    ran = {}
    for r in rows:
        t = r["peers"].get("islets_threads", {}).get("threads")
        if t is not None:
            ran.setdefault(int(t), []).append(r["spec"])
    counts = "; ".join(f"{t} on {', '.join(specs)}" for t, specs in sorted(ran.items())) or "—"
    return (f"threads: `{PEER_TITLE['islets_threads']}` is `islets::triangulate` with "
            f"`Options {{ threads: NonZeroUsize::new({THREADS}), .. }}` (the core's feature `parallel`): the Delaunay phase "
            "on vertical strips, one thread each, then a sequential merge; the constraints, the islet "
            "search and the output stay on one thread. Its ratio is to `islets`, which (like "
            "`islets (no-alloc)`) runs with `threads: NonZeroUsize::new(1)`; every other peer is single-threaded. `islets` "
            "(one thread, allocating) builds on a copy of the points in insertion order from 65 536 points, "
            "`islets (no-alloc)` in place (the same mesh). A strip has at least 1 024 points (`islets::MIN_STRIP_POINTS`), so "
            f"inputs below 2 048 points run on one thread in this column too. Threads that ran "
            f"(`Summary::threads`): {counts}. The "
            "triangles are the same set for any number of threads (`tests/parallel.rs`), in another "
            "order. On a machine shared with other jobs, a second thread may not be free.")


def runs_text(args):
    """What a median is taken over (`reps_for`, `rounds_for`)."""
    reps = f"{args.reps}" if args.reps else ("3" if args.quick else
                                             f"15 (5 above {SMALL_POINTS // 1000}k points, 3 above 300k)")
    rounds = f"{args.rounds}" if args.rounds else ("2" if args.quick else "3 (2 above 300k points, 1 above 2M)")
    return (f"all the runs of {rounds} processes per peer of {reps} runs each, the processes of a row "
            "taking turns (peer after peer, then again), so that a drift of the machine's speed "
            "falls on every peer alike")


def matrix_section(L, args, matrix, peers):
    """The matrix rows: their inputs, times and memory."""
    L.append("")
    L.append("Every peer runs in its own process per input and reads the same generated binary "
             "input file before timing. The timed region is the triangulation call plus the removal of "
             "the triangles outside the boundary and inside islets (nesting parity); no I/O. "
             "Times are medians of " + runs_text(args)
             + ", in milliseconds; `(r x)` is that peer's time over islets' (`islets::triangulate`, "
             "which allocates its workspace inside the call, as the peers do). "
             "`islets (no-alloc)` is `islets::triangulate_into` in a preallocated, pre-touched workspace. "
             + (f"`{PEER_TITLE['islets_threads']}` is `islets::triangulate` with its Delaunay phase on up to "
                f"{THREADS} threads (see the threads note); `islets` and `islets (no-alloc)` run on one. "
                if "islets_threads" in peers else "")
             + "`same_T`: islets' triangle count equals CGAL's; `T≠` marks any peer whose count differs from CGAL's.")
    L.append("")
    L.append("## Inputs")
    L.append("")
    L.append("- `rand_nN_kK`: N uniformly scattered points (SplitMix64, seed 1) in a 10 000 x 10 000 square "
             "whose boundary ring has sqrt(N)/2 points a side (8..1024), and K islets: star-shaped 8- to 16-gons "
             "on a jittered grid (ceil(sqrt K) cells a side, each islet within 0.45 of its cell), "
             "so they never overlap. `points` counts the islet and boundary vertices too: with "
             "1e4 points and 10 000 islets the islet vertices (~120 000) outnumber the scattered points; the islets "
             "shrink with the grid, so the cell stays valid and is not skipped. Scattered points fall inside islets "
             "too (they are triangulated and then removed with the islet).")
    L.append("- `gshhg_*`: `tests/data/gshhg_basemap/*.poly` (land, lakes, islands in lakes), rings rebuilt from "
             "the segment chains; Triangle also gets the file's hole seeds.")
    L.append("- `lake_nN`: N scattered points in the same square with one big lake (a wobbly circle of radius "
             "0.35 side, 1 024 vertices) holding an island (radius 0.12 side, 256 vertices): the lake's face is "
             "about a third of the mesh, far larger than islets' search stack.")
    L.append("- `lattice_MxM`: an integer lattice with no rings: every cell cocircular, a pure Delaunay test.")
    L.append("- `crossings_nN_kK`: N scattered points in the same square and boundary ring, and K breaklines: "
             "straight segments of random direction, each strictly inside the square, of length 0.5 to 1.5 x "
             "L with L = side x sqrt(2 pi / K) (250 for K = 10 000), so that each crosses about 4 others "
             "(issue #10's row: roads and ditches over a survey). `points` counts the 2K breakline ends; the "
             "points added at crossings are in the notes.")
    L.append("")
    L.append("## Time (ms)")
    L.append("")
    lines, notes = matrix_tables(matrix, peers)
    L += lines
    fastest = fastest_peer_lines(matrix)
    if fastest:
        L.append("")
        L.append("The fastest tuned peer of each `rand` row (of those whose triangle count is CGAL's), and "
                 "islets' margin over it (that peer's time over islets'):")
        L.append("")
        L += [f"- {f}" for f in fastest]
    if notes:
        L.append("")
        L.append("Triangle counts that differ from CGAL's:")
        L += [f"- {n}" for n in notes]
    L.append("")
    L.append("Notes:")
    L.append("")
    L += [f"- {n}" for n in run_notes(matrix, peers)]
    L.append("")
    L.append("## Memory")
    L.append("")
    L.append("`islets workspace B/pt` is `Summary.workspace_bytes` / points. The other columns are each peer "
             "process's peak resident memory (VmHWM) minus its resident memory after loading the input and "
             "before the first timed run, in MiB, and its ratio to islets' (`islets::triangulate`: its workspace, "
             "over whose front the triangles are packed, then copied out below 32 MiB of workspace "
             "and cut down in place above; pages it never touches are not resident). `islets (no-alloc)` holds a whole pre-touched workspace and a separate output array. "
             "Triangle's includes the numpy copies the Python wrapper makes.")
    L.append("")
    L += memory_table(matrix, peers)


def fmt_angle(x):
    return "—" if x is None else f"{x:.3g}"


def refine_ref(r):
    """A refinement row's Triangle: the C library's result (REFINE_REF), or the PyPI
    wrapper's if the C one did not run."""
    t = r["peers"].get(REFINE_REF, {})
    return t if "steiner" in t else r["peers"].get("triangle", {})


def refine_peers_table(rows):
    """Every refinement peer on every row: points added, triangles below the bound, the
    smallest angle, the time and its ratio to islets' default placement."""
    peers = [REFINE_REF, "triangle", "cdt_refine"]
    base_peer = "islets_refine_farthest"
    head = ["input", f"islets ({PLACEMENT_TITLE[base_peer]})"] + [PEER_TITLE[p] for p in peers]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        base = r["peers"].get(base_peer, {}).get("median_ms")
        tri_area = refine_ref(r).get("area")
        cells = [r["spec"]]
        for p in [base_peer] + peers:
            v = r["peers"].get(p, {})
            if "steiner" not in v:
                cells.append(v.get("error", "—"))
                continue
            c = (f"{int(v['steiner'])} pts, {v['below']} <{REFINE_BOUND:g}°, min {fmt_angle(v['min_angle'])}°, "
                 f"{fmt_ms(v['median_ms'])} ms")
            if p != base_peer and base:
                c += f" ({fmt_ratio(v['median_ms'] / base)})"
            if p == "cdt_refine" and tri_area and "area" in v:
                d = abs(v["area"] - tri_area) / abs(tri_area)
                if d > 1e-9:
                    c += f", area differs from Triangle's by {d:.1e}"
            cells.append(c)
        lines.append("| " + " | ".join(cells) + " |")
    return lines


PLACEMENT_TITLE = {"islets_refine_farthest": "`Placement::Farthest`"}


def refine_table(rows, peer="islets_refine"):
    head = ["input", "points", "segments", "hole seeds",
            "Steiner islets", "Steiner Triangle", "Steiner islets/Triangle",
            "T islets", "T Triangle", f"<{REFINE_BOUND:g}° islets", f"<{REFINE_BOUND:g}° Triangle",
            "min angle islets", "min angle Triangle", "islets ms", "Triangle ms", "time islets/Triangle",
            "first call islets/Triangle", "islets left input/budget/unsplit", "area rel. diff"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        i, t = r["peers"].get(peer, {}), refine_ref(r)
        cells = [r["spec"], str(r["points"]), str(r["segments"]), str(r["seeds"])]

        def both(key, fmt=str):
            return [fmt(v[key]) if key in v else v.get("error", "—") for v in (i, t)]
        si, st = i.get("steiner"), t.get("steiner")
        cells += [str(int(si)) if si is not None else i.get("error", "—"), str(st) if st is not None else t.get("error", "—"),
                  f"{si / st:.2f}" if si is not None and st else "—"]
        cells += both("triangles")
        cells += both("below")
        cells += both("min_angle", fmt_angle)
        cells += both("median_ms", fmt_ms)
        cells.append(f"{i['median_ms'] / t['median_ms']:.2f}" if "median_ms" in i and "median_ms" in t else "—")
        cells.append(f"{i['first_median_ms'] / t['first_median_ms']:.2f}"
                     if "first_median_ms" in i and "first_median_ms" in t else "—")
        cells.append("/".join(f"{i[k]:.0f}" for k in ("left_input_angle", "left_budget", "left_unsplit"))
                     if "left_budget" in i else "—")
        cells.append(f"{i['area_rel_diff']:.1e}" if "area_rel_diff" in i else "—")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def refine_section(L, args, rows):
    """The refinement rows (issue #13): islets' Quality::angle(30) against Triangle pq30."""
    n, k = REFINE_LAKES
    L.append("")
    L.append("## Quality refinement: islets `Quality::angle(30.0)` against Triangle `pq30`")
    L.append("")
    L.append("Both peers run in their own process on the same binary input file (read before timing): the "
             "points, the ring segments and the hole seeds. Triangle: its C library called directly "
             "(`triangle_peer.c`, `triangulate(\"pq30zQ\", ...)`, see README.md), "
             "with the file's hole seeds (`-p` eats from the convex hull and from each seed up to the "
             "segments); the PyPI wrapper's figures (the same mesh) are in the peers' table at the end. islets: `islets::triangulate` with `Options { domain: Domain::HoleSeeds, quality: "
             "Quality { placement, ..Quality::angle(30.0) }, ..Default }`, once with each placement "
             "(`islets-bench run islets_refine`, `islets_refine_petal` and `islets_refine_farthest`), and the same hole seeds as `Input::hole_seeds` (with no "
             "seeds, as on the Baltic file, both only eat from the hull). Times are the in-process call "
             "only, medians of " + runs_text(args)
             + ", in milliseconds. *first call*: the ratio of the medians of each process's first call "
             "alone (cold caches, and memory fresh from the kernel, as for a program that meshes once; "
             "one call per process, so a noisy figure, and not one of the targets below).")
    L.append("")
    L.append(f"- *Steiner*: points added: Triangle's output vertices minus its input points; islets' "
             "`Mesh::steiner.len()` (crossings and refinement; no input here has crossings, so all are "
             "refinement's, `Summary::refined`).")
    L.append(f"- *<{REFINE_BOUND:g}°*, *min angle*: from the output coordinates of each peer's last mesh by "
             "one function for both (`quality` in `peer_triangle.py`; islets' mesh is written by "
             "`islets-bench run islets_refine INPUT REPS MESH` after timing and read back): each triangle's "
             "smallest angle from `atan2(|cross|, dot)` at its corners, in degrees; the count is of triangles "
             f"whose smallest angle is below {REFINE_BOUND:g}.")
    L.append("- *islets left input/budget/unsplit*: islets' own `Summary::left_input_angle`, `left_budget`, "
             "`left_unsplit` (output triangles still failing the bound: forced by the input's angles, budget "
             "ran out, a segment that could not be split).")
    L.append("- *area rel. diff*: |islets' domain area − Triangle's| / Triangle's, each the `math.fsum` of its "
             "triangles' areas: the two meshes cover the same region.")
    L.append(f"- `refine_<file>`: `tests/data/gshhg_basemap/<file>.poly` (lon/lat degrees; land, lakes, "
             "islands in lakes), its hole seeds being the file's (one per lake; none in the Baltic file).")
    L.append(f"- `refine_lakes_n{n}_k{k}`: `islets-bench gen lakes {n} {k} {SEED}`: a lake district in a "
             "10 000 x 10 000 square: a wobbly coastline ring (4 096 vertices, radius about 4 600), up to "
             f"{k} lakes (star-shaped 12- to 31-gons on a jittered grid, never touching), an island in about one "
             f"lake in four, one hole seed per lake between its island and its shore, and {n} survey points "
             "scattered in the disc of radius 4 300 (in lakes and islands too).")
    sn, sk = REFINE_SHORE
    L.append(f"- `refine_shore_n{sn}_k{sk}`: `islets-bench gen shore {sn} {sk} {SEED}` (issue #27): lakes "
             "crowding a concave shore in a 1 000 x 1 000 square: a shore ring with three bays, sharp "
             "peninsulas (tips of 33 to 60 degrees) and narrow inlets, up to "
             f"{sk} lakes (star-shaped 10- to 23-gons) each placed 0.2 to 3 units from the nearest shore or lake, "
             f"an island in about one lake in three, one hole seed per lake, and {sn} points scattered inside the "
             "shore.")
    L.append("")
    for peer, what in (("islets_refine_farthest", "`Placement::Farthest` (the default)"),
                       ("islets_refine", "`Placement::OffCenter` (Triangle's placement; the C "
                                         "ABI's 0, the default before islets 0.4)"),
                       ("islets_refine_petal", "`Placement::Petal`")):
        L.append(f"### islets with {what}")
        L.append("")
        L += refine_table(rows, peer)
        tgt = []
        for r in rows:
            i, t = r["peers"].get(peer, {}), refine_ref(r)
            if "steiner" not in i or "steiner" not in t:
                continue
            miss = []
            if i["below"] > t["below"]:
                miss.append(f"more triangles below {REFINE_BOUND:g}° ({i['below']} vs {t['below']})")
            if t["steiner"] and i["steiner"] > 0.85 * t["steiner"]:
                miss.append(f"Steiner {i['steiner'] / t['steiner']:.2f}x > 0.85x")
            if i["median_ms"] > t["median_ms"]:
                miss.append(f"time {i['median_ms'] / t['median_ms']:.2f}x > 1x")
            tgt.append(f"{r['spec']}: " + ("; ".join(miss) if miss else "all met"))
        if tgt:
            L.append("")
            L.append("Issue #13's targets (no more triangles below 30° than Triangle, at most 0.85x its "
                     "Steiner points, no slower), row by row: " + ". ".join(tgt) + ".")
        L.append("")
    L.append("### Every refinement peer")
    L.append("")
    L.append(f"Points added, triangles below {REFINE_BOUND:g}°, smallest angle and time of each peer, the "
             "ratio being the peer's time over islets' (default placement). Triangle (PyPI): "
             "`triangle.triangulate(data, \"pq30Q\")`, its time including the wrapper's numpy copies. "
             "CDT: artem-ogre/CDT through PyPI `pythoncdt`, `refine_triangles` with "
             f"`RefinementCriterion.SMALLEST_ANGLE` at {REFINE_BOUND:g}° after "
             "`collect_outer_triangles_and_holes` (nesting parity: CDT takes no hole seeds, so its domain "
             "is checked against Triangle's by area, and a cell says so when they differ), then "
             "`finalize_triangulation` (`peer_cdt_refine.py`); its mesh is read back after timing and "
             "measured by the same `quality` function."
             + (" In quick mode CDT runs one call per input, in the first round only (its calls take seconds)."
                if args.quick else ""))
    L.append("")
    L += refine_peers_table(rows)
    L.append("")


def write_report(path, args, info, started, elapsed, matrix, t1, refine=()):
    peers = args.peers
    L = []
    mode = "quick" if args.quick else "full"
    if refine and not matrix and not t1:
        L.append(f"# islets against Triangle: quality refinement ({mode} mode)")
    else:
        L.append(f"# islets against its peers ({mode} mode)")
    L.append("")
    L.append(f"- command: `{args.command}` (from the repository root)")
    L.append(f"- date: {started} (took {elapsed / 60:.1f} min)")
    L.append(f"- machine: {info['nproc']} cores, {info['cpu']}, {info['memory']} RAM, {info['os']}; "
             f"load average at the end {info['loadavg']} (shared with other jobs: timings are noisy)")
    core = f" (core `src/` last changed at `{info['core_commit']}`)" if info.get("core_commit") else ""
    L.append(f"- islets at `{info['islets_commit']}`{core}, {info['rustc']}, release, `lto = true`, "
             f"`codegen-units = 1`, no `target-cpu`")
    L.append(f"- peers: CGAL {info['cgal']} (g++ `-O3 -DNDEBUG -DCGAL_NDEBUG`, {info['gxx']}), "
             f"Triangle 1.6 from source (gcc `-O3 -DTRILIBRARY -DNO_TIMER -DREDUCED`, {info.get('gcc', '?')}) "
             f"and via PyPI `triangle` {info['triangle']} (numpy {info['numpy']}), crates {info['crates']}, "
             f"PyPI `pythoncdt` {info.get('pythoncdt', '?')} (refinement); configurations in benches/README.md")
    if matrix:
        matrix_section(L, args, matrix, peers)
    if refine:
        refine_section(L, args, refine)
    if t1:
        L.append("")
        L.append("## Table 1 of the paper, reproduced and extended: islet search vs centroid point-in-polygon")
        L.append("")
        L.append("The paper (Wei & Liu 2010) times its islet search against the \"triangle center of gravity\" "
                 "method on 2 to 5 islets (2.5 vs 4.5 ms ... 5.3 vs 8 ms). Here, on the `rand_nN_kK` inputs:")
        L.append("")
        L.append("- *islet search*: from the start of `Phase::Islets` to the start of `Phase::Output` in "
                 "`islets::triangulate` with an `Options::observer` and `Domain::Nesting` (islets removed): the ring table, the "
                 "ring checks, the nesting and the flood of the removed faces. *search + output* runs on to "
                 "`Phase::Done` and adds writing every kept triangle (one O(T) pass that the centroid "
                 "method, which only classifies, does not do).")
        L.append("- *CDT*: from `Phase::Validate` to `Phase::Islets` in the same call: the triangulation and its "
                 "constraints, before any classification. It is the input both methods need.")
        L.append("- *centroid PIP*: the baseline. It runs over every triangle of the full triangulation of the "
                 "convex hull (islets with `Domain::ConvexHull`, `keep_islets = true`; the boundary ring lies on "
                 "the hull here). Each triangle's centroid is tested against every islet polygon: bounding box "
                 "first, then a crossing-number test; an odd count puts it in an islet. *CDT + centroid* is the "
                 "whole baseline pipeline, and *islets total* is islets' whole call.")
        L.append("- *same islet triangles*: the baseline finds exactly as many islet triangles as the search "
                 "(`Summary.islet_triangles`).")
        L.append("- Medians of 3 runs (1 run when 2 x V x islets > 2e9, V taken as the scattered points plus 12 per islet).")
        L.append("")
        L += table1_table(t1)
    L.append("")
    with open(path, "w") as f:
        f.write("\n".join(L))
    log(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="small sizes only (< 2 minutes)")
    ap.add_argument("--reps", type=int, default=0, help="runs per peer process (default 3 quick, 5/3 full)")
    ap.add_argument("--rounds", type=int, default=0,
                    help="processes per peer and input, run in turn with the others (default 2 quick, 3 full; 2 above 300k points, 1 above 2M)")
    ap.add_argument("--peers", default=",".join(PEERS), help="comma-separated subset of " + ",".join(PEERS))
    ap.add_argument("--skip-peers", default="", help="peers not to run")
    ap.add_argument("--timeout", type=float, default=0, help="seconds per peer process (default 20 quick, 300 full)")
    ap.add_argument("--min-timeout", type=float, default=15,
                    help="least timeout for islets when it is scaled from the peers' times")
    ap.add_argument("--only", default="", help="run only inputs whose name contains this")
    ap.add_argument("--no-table1", action="store_true")
    ap.add_argument("--out", default="",
                    help="report path (default benches/RESULTS.md, or RESULTS-quick.md, or RESULTS-refine.md "
                         "when only refinement rows run)")
    ap.add_argument("--command", default="python3 benches/bench.py " + " ".join(sys.argv[1:]))
    ap.add_argument("--report-from", default="",
                    help="rewrite the report from a saved target/results-*.json without running anything")
    args = ap.parse_args()
    args.timeout = args.timeout or (20 if args.quick else 300)
    args.peers = [p for p in args.peers.split(",") if p]
    args.skip_peers = [p for p in args.skip_peers.split(",") if p]
    for p in args.peers:
        if p not in PEERS:
            ap.error(f"unknown peer {p}")
    out = args.out or os.path.join(HERE, "RESULTS-quick.md" if args.quick else "RESULTS.md")
    if args.report_from:
        saved = json.load(open(args.report_from))
        args.command = saved["command"]
        write_report(out, args, saved["info"], saved["started"], saved["elapsed"], saved["matrix"],
                     saved["table1"], saved.get("refine", []))
        print(open(out).read())
        return
    started = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    t0 = time.monotonic()
    specs = [s for s in matrix_specs(args.quick) if args.only in s.name]
    rspecs = [s for s in refine_specs(args.quick) if args.only in s.name]
    if not args.out and rspecs and not specs:
        out = os.path.join(HERE, "RESULTS-refine.md")
    log(f"generating {len(specs) + len(rspecs)} inputs into {INPUTS}")
    for s in specs + rspecs:
        s.ensure()
    matrix = []
    if specs:
        log("running the matrix")
        matrix = run_matrix(specs, args)
    refine = []
    if rspecs:
        log("running the refinement rows")
        refine = run_refine(rspecs, args)
    t1 = []
    if not args.no_table1:
        log("running Table 1")
        t1 = run_table1([s for s in table1_specs(args.quick) if args.only in s.name], args)
    elapsed = time.monotonic() - t0
    info = machine_info()
    raw = os.path.join(TARGET, f"results-{'quick' if args.quick else 'full'}.json")
    with open(raw, "w") as f:
        json.dump({"info": info, "command": args.command, "started": started, "elapsed": elapsed,
                   "matrix": matrix, "table1": t1, "refine": refine}, f, indent=1)
    write_report(out, args, info, started, elapsed, matrix, t1, refine)
    print(open(out).read())
    # A wrong count is a failure of the run, not just a number in the table.
    bad = [f"{r['spec']}: islets T = {r['peers']['islets']['triangles']}, CGAL T = {r['peers']['cgal']['triangles']}"
           for r in matrix if "triangles" in r["peers"].get("islets", {}) and "triangles" in r["peers"].get("cgal", {})
           and r["peers"]["islets"]["triangles"] != r["peers"]["cgal"]["triangles"]]
    bad += [f"table1 {r['spec']}: search {r['islet_triangles']} islet triangles, centroid {r['centroid_islet_triangles']}"
            for r in t1 if "error" not in r and r["islet_triangles"] != r["centroid_islet_triangles"]]
    bad += [f"{r['spec']}: islets on {THREADS} threads T = {r['peers']['islets_threads']['triangles']}, "
            f"on one T = {r['peers']['islets']['triangles']}" for r in matrix
            if "triangles" in r["peers"].get("islets_threads", {}) and "triangles" in r["peers"].get("islets", {})
            and r["peers"]["islets_threads"]["triangles"] != r["peers"]["islets"]["triangles"]]
    bad += [f"{r['spec']}: islets failed: {r['peers']['islets']['error']}" for r in matrix
            if "error" in r["peers"].get("islets", {}) and r["peers"]["islets"]["error"] != "skipped"]
    bad += [f"table1 {r['spec']}: {r['error']}" for r in t1 if "error" in r]
    for r in refine:
        tc, tp = r["peers"].get("triangle_c", {}), r["peers"].get("triangle", {})
        if "steiner" in tc and "steiner" in tp and (tc["steiner"], tc["triangles"]) != (tp["steiner"], tp["triangles"]):
            bad.append(f"{r['spec']}: Triangle (C) added {tc['steiner']} points and made {tc['triangles']} "
                       f"triangles, Triangle (PyPI) {tp['steiner']} and {tp['triangles']}")
        for peer in REFINE_PEERS:
            i = r["peers"][peer]
            if "error" in i:
                bad.append(f"{r['spec']}: {peer} failed: {i['error']}")
            elif i.get("nonpositive"):
                bad.append(f"{r['spec']}: {peer} wrote {i['nonpositive']} triangles of area <= 0")
            elif i.get("area_rel_diff", 0) > 1e-9:
                bad.append(f"{r['spec']}: {peer}'s domain area differs from Triangle's by {i['area_rel_diff']:.1e}")
    for b in bad:
        log("MISMATCH " + b)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
