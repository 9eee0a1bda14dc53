#!/usr/bin/env python3
"""The ABI check: include/islets.h against the committed snapshot c_tests/abi.txt.

The snapshot lists, one line each, the SONAME, every function prototype, every
enumerator and constant macro with its value, and the size, alignment and every field
(type, offset, size) of every public struct. The layouts come from the C compiler
(sizeof, offsetof, _Alignof of a program generated from the header), not from a parse.

    c_tests/abi_check.py            compare; exit 1 on any difference
    c_tests/abi_check.py --update   rewrite the snapshot (refused when something existing
                                    changed or went away under the same SONAME)

The policy it enforces (README, "ABI policy"): under one SONAME the ABI only grows.
A line of the snapshot that is missing or different now is a break: it needs the next
SONAME (the ABI major in ffi/Cargo.toml, [package.metadata.capi.library] version).
Lines that are new are additions: allowed, and recorded with --update. A struct that
begins with `size_t struct_size` may grow at its end (its size line may grow, its
alignment stays), with every new field at or after its previous size: a new field inside
the old size (in its padding) is a break, since an older library could not tell it was
set. The header's static inline functions (the islets_*_init set-ups) are compiled into
the caller: they are API, not ABI, and are left out.
The ISLETS_VERSION_* macros are the crate version, not the ABI, and are left out.
"""

import os
import platform
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# ISLETS_ABI_HEADER: another header to check (c_tests/run.sh checks that breaks are caught).
HEADER = os.environ.get("ISLETS_ABI_HEADER") or os.path.join(ROOT, "include", "islets.h")
SNAPSHOT = os.path.join(ROOT, "c_tests", "abi.txt")
FFI_TOML = os.path.join(ROOT, "ffi", "Cargo.toml")
# Layout lines hold for this target only; elsewhere the rest is still compared.
LAYOUT_TARGET = "x86_64"


def soname():
    """libislets.so.MAJOR from the ABI version in ffi/Cargo.toml."""
    text = open(FFI_TOML).read()
    sect = re.search(r"^\[package\.metadata\.capi\.library\]\n(.*?)(?=^\[|\Z)", text, re.M | re.S)
    if not sect:
        sys.exit("abi_check: ffi/Cargo.toml has no [package.metadata.capi.library]")
    name = re.search(r'^name\s*=\s*"([^"]+)"', sect.group(1), re.M)
    version = re.search(r'^version\s*=\s*"(\d+)\.', sect.group(1), re.M)
    if not (name and version):
        sys.exit("abi_check: [package.metadata.capi.library] needs name and version")
    return f"lib{name.group(1)}.so.{version.group(1)}"


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def parse(header):
    """(functions, enumerators, macros, structs {name: [(type, field)]}) of the header."""
    code = strip_comments(header)
    code = re.sub(r"^static inline [^{;]*\{.*?^\}", "", code, flags=re.M | re.S)
    functions = []
    for m in re.finditer(r"^([a-z][\w \*]*?\bislets_\w+\([^;]*\));", code, re.M):
        functions.append(" ".join(m.group(1).split()).replace("( ", "(").replace(" )", ")"))
    enumerators = re.findall(r"^\s+(ISLETS_[A-Z0-9_]+)\s*=", code, re.M)
    macros = [
        m
        for m in re.findall(r"^#define[ \t]+(ISLETS_[A-Z0-9_]+)[ \t]+\S", code, re.M)
        if not m.startswith("ISLETS_VERSION_")
    ]
    structs = {}
    for m in re.finditer(r"^typedef struct (\w+) \{\n(.*?)^\} \1;", code, re.M | re.S):
        fields = []
        for decl in m.group(2).split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            p = re.match(r"(.*?)\(\*(\w+)\)(\[\w+\])$", decl)  # a pointer to an array
            if p:
                fields.append((f"{p.group(1).strip()} (*){p.group(3)}", p.group(2)))
                continue
            f = re.match(r"(.*?)(\w+)(\[\w+\])?$", decl)
            if not f:
                sys.exit(f"abi_check: cannot read the field {decl!r} of {m.group(1)}")
            fields.append(((f.group(1).strip() + (f.group(3) or "")).strip(), f.group(2)))
        structs[m.group(1)] = fields
    return functions, enumerators, macros, structs


def layout_program(enumerators, macros, structs):
    out = ['#include <stdalign.h>', '#include <stddef.h>', '#include <stdio.h>',
           f'#include "{HEADER}"', "int main(void) {"]
    for name in enumerators + macros:
        kind = "enum" if name in enumerators else "define"
        out.append(f'    printf("{kind} {name} = %llu\\n", (unsigned long long)({name}));')
    for s, fields in structs.items():
        out.append(f'    printf("struct {s} size %zu align %zu\\n", sizeof(struct {s}), '
                   f"alignof(struct {s}));")
        for ty, f in fields:
            out.append(f'    printf("field {s}.{f} ({ty}) offset %zu size %zu\\n", '
                       f"offsetof(struct {s}, {f}), sizeof(((struct {s} *)0)->{f}));")
    out += ["    return 0;", "}"]
    return "\n".join(out) + "\n"


def current():
    functions, enumerators, macros, structs = parse(open(HEADER).read())
    with tempfile.TemporaryDirectory() as tmp:
        src, exe = os.path.join(tmp, "layout.c"), os.path.join(tmp, "layout")
        open(src, "w").write(layout_program(enumerators, macros, structs))
        cc = os.environ.get("CC", "cc")
        subprocess.run([cc, "-std=c11", "-Wall", "-Werror", src, "-o", exe], check=True)
        printed = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    lines = [f"soname {soname()}"] + [f"function {f}" for f in functions]
    lines += printed.splitlines()
    return lines


def is_layout(line):
    return line.startswith(("struct ", "field "))


STRUCT = re.compile(r"^struct (\w+) size (\d+) align (\d+)$")
FIELD = re.compile(r"^field (\w+)\.(\w+) \(.*\) offset (\d+) size (\d+)$")


def grown(old, now):
    """The lines of `old` missing from `now` that are growth of a struct with a leading
    struct_size (its size line, grown at its end), and the breaks such growth hides: new
    fields inside a grown struct's old size."""
    extensible = {m.group(1) for m in map(FIELD.match, now)
                  if m and m.group(2) == "struct_size" and m.group(3) == "0"}
    sizes_now = {m.group(1): (int(m.group(2)), m.group(3)) for m in map(STRUCT.match, now) if m}
    allowed, breaks = set(), []
    for line in old:
        m = STRUCT.match(line)
        if not m or line in now or m.group(1) not in extensible:
            continue
        name, size, align = m.group(1), int(m.group(2)), m.group(3)
        if name in sizes_now and sizes_now[name][0] >= size and sizes_now[name][1] == align:
            allowed.add(line)
            for f in map(FIELD.match, now):
                if f and f.group(1) == name and f.group(0) not in old and int(f.group(3)) < size:
                    breaks.append(f"{f.group(0)} (inside the old size {size} of {name})")
    return allowed, breaks


def main():
    update = sys.argv[1:] == ["--update"]
    if update and HEADER != os.path.join(ROOT, "include", "islets.h"):
        sys.exit("abi_check: --update records include/islets.h only")
    if sys.argv[1:] not in ([], ["--update"]):
        sys.exit(__doc__)
    now = current()
    old = open(SNAPSHOT).read().splitlines() if os.path.exists(SNAPSHOT) else []
    old = [l for l in old if l and not l.startswith("#")]
    if platform.machine() != LAYOUT_TARGET:
        print(f"abi_check: layouts are recorded for {LAYOUT_TARGET}; comparing the rest only")
        now, old = [l for l in now if not is_layout(l)], [l for l in old if not is_layout(l)]
    same_soname = [l for l in old if l.startswith("soname ")] == [now[0]]
    allowed, hidden = grown(old, now)
    gone = [l for l in old if l not in now and not l.startswith("soname ") and l not in allowed]
    added = [l for l in now if l not in old]
    for l in gone:
        print(f"  changed or removed: {l}")
    for l in hidden:
        print(f"  new field inside a struct's old size: {l}")
    gone += hidden
    for l in sorted(allowed):
        print(f"  grown at its end: {l}")
    for l in added:
        print(f"  new: {l}")
    if gone and same_soname:
        print(f"abi_check: the ABI broke under the same SONAME ({now[0][7:]}): restore the "
              "lines above, or bump the ABI major in ffi/Cargo.toml "
              "([package.metadata.capi.library] version) and run c_tests/abi_check.py --update")
        return 1
    if update:
        with open(SNAPSHOT, "w") as f:
            f.write("# The C ABI of libislets (x86_64 layouts), checked by c_tests/abi_check.py.\n"
                    "# Regenerate with c_tests/abi_check.py --update; never edit by hand.\n")
            f.write("\n".join(now) + "\n")
        print(f"abi_check: wrote {os.path.relpath(SNAPSHOT, ROOT)} ({len(now)} lines)")
        return 0
    if gone or added or allowed:
        print("abi_check: include/islets.h differs from c_tests/abi.txt: run "
              "c_tests/abi_check.py --update and commit the snapshot")
        return 1
    print(f"abi_check: the ABI matches c_tests/abi.txt ({len(now)} lines, {now[0][7:]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
