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
Lines that are new are additions: allowed, and recorded with --update.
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
    gone = [l for l in old if l not in now and not l.startswith("soname ")]
    added = [l for l in now if l not in old]
    for l in gone:
        print(f"  changed or removed: {l}")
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
    if gone or added:
        print("abi_check: include/islets.h differs from c_tests/abi.txt: run "
              "c_tests/abi_check.py --update and commit the snapshot")
        return 1
    print(f"abi_check: the ABI matches c_tests/abi.txt ({len(now)} lines, {now[0][7:]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
