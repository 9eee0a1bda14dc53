"""Helper of compare_revisions.sh (python3 standard library only).

    compare_revisions.py poly IN.islb OUT.poly     an ISLB input as a Triangle .poly for the CLI
    compare_revisions.py counts RUN.json OUT       the mesh counts of an `islets-bench run` line
    compare_revisions.py info FILE...              "V vertices, T triangles" of a mesh dump
    compare_revisions.py diff OLD... -- NEW...     what differs between two dumps that are not
                                                   byte for byte the same (the note of the table)
    compare_revisions.py ir CACHEGRIND.out         the instruction count (Ir) of a cachegrind run
    compare_revisions.py table ROWS.tsv            the markdown table of the comparison

The .poly keeps the ISLB file's point order and numbering (0-based), gives every ring and
every breakline a segment marker of its own (rings 1..R, breaklines R+1..), and lists no
hole seeds: the plain peers of islets-bench do not pass them either. Coordinates are
written by repr(), the shortest text that reads back as the same double.
"""
import json
import struct
import sys


def die(msg):
    print(f"compare_revisions.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_islb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic = data[:8]
    if magic == b"ISLB0001":
        np_, nr, ni, ns = struct.unpack_from("<4Q", data, 8)
        nb = nbi = 0
        o = 40
    elif magic == b"ISLB0002":
        np_, nr, ni, ns, nb, nbi = struct.unpack_from("<6Q", data, 8)
        o = 56
    else:
        die(f"{path}: not an ISLB0001 or ISLB0002 file")
    need = o + 16 * np_ + 4 * (nr + 1 + ni + nr) + 16 * ns + (4 * (nb + 1 + nbi) if magic == b"ISLB0002" else 0)
    if len(data) != need:
        die(f"{path}: {len(data)} bytes, the header says {need}")
    xy = struct.unpack_from(f"<{2 * np_}d", data, o)
    o += 16 * np_
    ring_starts = struct.unpack_from(f"<{nr + 1}I", data, o)
    o += 4 * (nr + 1)
    ring_indices = struct.unpack_from(f"<{ni}I", data, o)
    o += 4 * ni + 4 * nr + 16 * ns  # depths and hole seeds are not needed here
    bl_starts, bl_indices = (), ()
    if magic == b"ISLB0002":
        bl_starts = struct.unpack_from(f"<{nb + 1}I", data, o)
        o += 4 * (nb + 1)
        bl_indices = struct.unpack_from(f"<{nbi}I", data, o)
    return xy, ring_starts if nr else (), ring_indices, bl_starts, bl_indices


def cmd_poly(src, dst):
    xy, rs, ri, bs, bi = read_islb(src)
    n = len(xy) // 2
    segs = []
    for k in range(len(rs) - 1 if rs else 0):
        ring = ri[rs[k]:rs[k + 1]]
        m = len(ring)
        for i in range(m):
            segs.append((ring[i], ring[(i + 1) % m], k + 1))
    n_rings = len(rs) - 1 if rs else 0
    for j in range(len(bs) - 1 if bs else 0):
        line = bi[bs[j]:bs[j + 1]]
        for i in range(len(line) - 1):
            segs.append((line[i], line[i + 1], n_rings + j + 1))
    out = [f"# {src} as a Triangle .poly (compare_revisions.py)\n", f"{n} 2 0 0\n"]
    r = repr
    out.extend(f"{i} {r(xy[2 * i])} {r(xy[2 * i + 1])}\n" for i in range(n))
    out.append(f"{len(segs)} 1\n")
    out.extend(f"{i} {a} {b} {g}\n" for i, (a, b, g) in enumerate(segs))
    out.append("0\n")
    with open(dst, "w") as f:
        f.writelines(out)


def cmd_counts(src, dst):
    with open(src) as f:
        lines = [l for l in f.read().splitlines() if l.strip()]
    if not lines:
        die(f"{src}: no JSON line from islets-bench run")
    try:
        run = json.loads(lines[-1])
    except ValueError as e:
        die(f"{src}: not JSON: {e}")
    with open(dst, "w") as f:
        for k in ("points", "triangles", "steiner"):
            if k in run:
                f.write(f"{k} {int(run[k])}\n")


def first_fields(path):
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                return line
    die(f"{path}: empty")


def mesh_info(paths):
    """(vertices, triangles) of a dump: an ISLM file, a .node/.ele pair or a counts file."""
    v = t = None
    for p in paths:
        if p.endswith(".islm"):
            with open(p, "rb") as f:
                head = f.read(24)
            if head[:8] != b"ISLM0001":
                die(f"{p}: not an ISLM0001 mesh")
            v, t = struct.unpack_from("<2Q", head, 8)
        elif p.endswith(".node"):
            v = int(first_fields(p)[0])
        elif p.endswith(".ele"):
            t = int(first_fields(p)[0])
        elif p.endswith(".counts"):
            with open(p) as f:
                c = dict(l.split() for l in f if l.strip())
            t = int(c["triangles"])
            if "points" in c and "steiner" in c:
                v = int(c["points"]) + int(c["steiner"])
    return v, t


def fmt_vt(vt):
    v, t = vt
    vs = "?" if v is None else f"{v:,}"
    ts = "?" if t is None else f"{t:,}"
    return f"{vs} v, {ts} t"


def cmd_info(paths):
    print(fmt_vt(mesh_info(paths)))


def load_mesh(paths):
    """(vertex coordinates, triangles) of an ISLM file or a .node/.ele pair: a list of
    (x, y) pairs and a list of index triples; None for a counts file (nothing more to
    tell than its counts)."""
    verts, tris = None, None
    for p in paths:
        if p.endswith(".islm"):
            with open(p, "rb") as f:
                data = f.read()
            nv, nt = struct.unpack_from("<2Q", data, 8)
            xy = struct.unpack_from(f"<{2 * nv}d", data, 24)
            verts = list(zip(xy[0::2], xy[1::2]))
            flat = struct.unpack_from(f"<{3 * nt}I", data, 24 + 16 * nv)
            tris = list(zip(flat[0::3], flat[1::3], flat[2::3]))
        elif p.endswith(".node"):
            # Header: count, 2, attributes, markers; rows: number x y attributes [marker].
            tok = tokens(p)
            nv, attrs, marks = int(tok[0]), int(tok[2]), int(tok[3])
            w, body = 3 + attrs + marks, tok[4:]
            if len(body) != w * nv:
                die(f"{p}: {len(body)} numbers after the header, expected {w * nv}")
            verts = list(zip(map(float, body[1::w]), map(float, body[2::w])))
            base = int(body[0]) if nv else 0
        elif p.endswith(".ele"):
            # Header: count, 3, attributes; rows: number a b c attributes.
            tok = tokens(p)
            nt, attrs = int(tok[0]), int(tok[2])
            w, body = 4 + attrs, tok[3:]
            if len(body) != w * nt:
                die(f"{p}: {len(body)} numbers after the header, expected {w * nt}")
            tris = list(zip(map(int, body[1::w]), map(int, body[2::w]), map(int, body[3::w])))
        else:
            return None
    if any(p.endswith(".node") for p in paths) and base:
        tris = [(a - base, b - base, c - base) for a, b, c in tris]
    return verts, tris


def tokens(path):
    with open(path) as f:
        text = f.read()
    if "#" in text:
        text = "\n".join(l.split("#", 1)[0] for l in text.splitlines())
    return text.split()


def canon(t):
    """A triangle rotated to start at its smallest corner (its orientation kept)."""
    a, b, c = t
    if a <= b and a <= c:
        return t
    return (b, c, a) if b <= c else (c, a, b)


def cmd_diff(args):
    """What differs between two dumps of one mesh: their counts, then whether the vertex
    lists are equal, then the triangles: by vertex index when the vertex lists are equal
    (a mesh has no triangle twice, so equal sets of as many triangles are the same
    triangles, in some order), else by the coordinates of their corners."""
    if "--" not in args:
        die("diff OLD... -- NEW...")
    k = args.index("--")
    old, new = args[:k], args[k + 1:]
    vo, vn = mesh_info(old), mesh_info(new)
    counts = f"{fmt_vt(vo)} at both" if vo == vn else f"old {fmt_vt(vo)}; new {fmt_vt(vn)}"
    mo, mn = load_mesh(old), load_mesh(new)
    if mo is None or mn is None:
        print(counts)
        return
    (verts_o, tris_o), (verts_n, tris_n) = mo, mn
    what = []
    if verts_o == verts_n:
        what.append("the same vertices")
        co, cn = [canon(t) for t in tris_o], [canon(t) for t in tris_n]
        by = ""
    else:
        if sorted(verts_o) == sorted(verts_n):
            what.append("the same vertices in another order")
        else:
            gone, added = len(set(verts_o) - set(verts_n)), len(set(verts_n) - set(verts_o))
            what.append(f"{gone:,} vertices of old not in new, {added:,} of new not in old")
        co = [canon((verts_o[a], verts_o[b], verts_o[c])) for a, b, c in tris_o]
        cn = [canon((verts_n[a], verts_n[b], verts_n[c])) for a, b, c in tris_n]
        by = " (by coordinates)"
    if tris_o == tris_n:
        what.append("the same triangles in the same order")
    else:
        so, sn = set(co), set(cn)
        if len(co) == len(cn) == len(so) == len(sn) and so == sn:
            what.append(f"the same triangles{by}" + (" in another order" if co != cn else ", other rotations"))
        else:
            gone, added = len(so - sn), len(sn - so)
            what.append(f"{gone:,} triangles of old not in new, {added:,} of new not in old{by}")
    print(f"{counts}: {', '.join(what)}")


def cmd_ir(path):
    events, summary = None, None
    with open(path) as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("summary:"):
                summary = line.split()[1:]
    if not events or not summary or "Ir" not in events:
        die(f"{path}: no Ir summary in the cachegrind output")
    print(summary[events.index("Ir")])


def cmd_table(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.strip():
                rows.append(line.rstrip("\n").split("\t"))
    out = ["| input | mode | compared | identical | Ir old | Ir new | ratio | note |",
           "| --- | --- | --- | --- | ---: | ---: | ---: | --- |"]
    for r in rows:
        if len(r) != 7:
            die(f"{path}: a row with {len(r)} fields, expected 7: {r}")
        inp, mode, compared, same, note, ir_old, ir_new = r
        ratio = "—"
        if ir_old.isdigit() and ir_new.isdigit() and int(ir_old) > 0:
            ratio = f"{int(ir_new) / int(ir_old):.3f}"
        fmt = lambda x: f"{int(x):,}" if x.isdigit() else (x or "—")
        out.append(f"| {inp} | {mode} | {compared} | {same} | {fmt(ir_old)} | {fmt(ir_new)} | {ratio} | {note} |")
    print("\n".join(out))


def main(argv):
    if len(argv) < 2:
        die("usage: compare_revisions.py poly|counts|info|ir|table ... (see its docstring)")
    cmd, args = argv[1], argv[2:]
    if cmd == "poly" and len(args) == 2:
        cmd_poly(*args)
    elif cmd == "counts" and len(args) == 2:
        cmd_counts(*args)
    elif cmd == "info" and args:
        cmd_info(args)
    elif cmd == "diff" and args:
        cmd_diff(args)
    elif cmd == "ir" and len(args) == 1:
        cmd_ir(args[0])
    elif cmd == "table" and len(args) == 1:
        cmd_table(args[0])
    else:
        die(f"bad arguments for {cmd!r}: {args} (see the docstring)")


if __name__ == "__main__":
    main(sys.argv)
