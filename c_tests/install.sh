#!/usr/bin/env bash
# Installs libislets with cargo-c into a temporary prefix, exactly as the README says, and
# checks what a downstream C project gets: the files, the SONAME, the pkg-config file,
# and c_tests/downstream/ built and run three ways (pkg-config shared, pkg-config
# --static, CMake shared and static).
# Needs: cargo-c (cargo cinstall), pkg-config, cmake, a C compiler, readelf.
# Exits non-zero on the first failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="$(mktemp -d)"
build="$(mktemp -d)"
trap 'rm -rf "$prefix" "$build"' EXIT
cd "$root"

fail() { echo "install: $*" >&2; exit 1; }
version="$(cargo metadata --no-deps --format-version 1 |
    python3 -c 'import json,sys; print(next(p["version"] for p in json.load(sys.stdin)["packages"] if p["name"] == "islets-ffi"))')"
expect_output() { # expect_output PROGRAM
    local out
    out="$("$1")" || fail "$1 failed"
    [ "$out" = "islets $version: 8 triangles" ] || fail "$1 printed '$out'"
    echo "$1: $out"
}
needs_islets_so() { # needs_islets_so PROGRAM yes|no
    local needed
    needed="$(readelf -d "$1" | grep -c 'NEEDED.*libislets' || true)"
    if [ "$2" = yes ]; then
        readelf -d "$1" | grep -q "NEEDED.*\[$soname\]" || fail "$1 does not need $soname"
    elif [ "$needed" -ne 0 ]; then
        fail "$1 was to link libislets statically, but needs it at run time"
    fi
}

echo "=== cargo cinstall --release -p islets-ffi --prefix $prefix --libdir $prefix/lib"
cargo cinstall --release -p islets-ffi --prefix "$prefix" --libdir "$prefix/lib"

soname="$(grep '^soname ' c_tests/abi.txt | cut -d' ' -f2)"
echo "=== installed files (SONAME $soname)"
(cd "$prefix" && find . -type f -o -type l | sort)
for f in "lib/$soname" lib/libislets.so lib/libislets.a include/islets/islets.h \
    lib/pkgconfig/islets.pc share/islets/cmake/islets-config.cmake \
    share/islets/cmake/islets-config-version.cmake; do
    [ -e "$prefix/$f" ] || fail "missing $f"
done
[ -L "$prefix/lib/libislets.so" ] || fail "lib/libislets.so is not a link"
got="$(readelf -d "$prefix/lib/libislets.so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')"
[ "$got" = "$soname" ] || fail "SONAME is '$got', c_tests/abi.txt says $soname"
cmp -s include/islets.h "$prefix/include/islets/islets.h" ||
    fail "the installed header is not include/islets.h"
echo "SONAME $got; the header is include/islets.h"

export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
echo "=== islets.pc"
cat "$prefix/lib/pkgconfig/islets.pc"
pkg-config --exists islets || fail "pkg-config does not find islets"
pkg-config --static --libs islets | grep -q -- '-lpthread' || fail "Libs.private lacks -lpthread"
CFLAGS="-std=c99 -Wall -Wextra -Werror -pedantic"

echo "=== pkg-config, shared"
# shellcheck disable=SC2046
cc $CFLAGS c_tests/downstream/main.c $(pkg-config --cflags --libs islets) \
    -Wl,-rpath,"$prefix/lib" -o "$build/pc_shared"
needs_islets_so "$build/pc_shared" yes
expect_output "$build/pc_shared"

echo "=== pkg-config --static"
# With the shared library beside the archive, the linker is told to take the archive.
libs="$(pkg-config --static --libs islets)"
# shellcheck disable=SC2046
cc $CFLAGS c_tests/downstream/main.c $(pkg-config --static --cflags islets) \
    ${libs/-lislets/-l:libislets.a} -o "$build/pc_static"
needs_islets_so "$build/pc_static" no
expect_output "$build/pc_static"

echo "=== CMake: find_package(islets 0.5), islets::islets and islets::islets_static"
cmake -S c_tests/downstream -B "$build/cmake" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS="$CFLAGS" > "$build/cmake.log" ||
    { cat "$build/cmake.log"; fail "cmake configure"; }
cmake --build "$build/cmake" > "$build/cmake-build.log" ||
    { cat "$build/cmake-build.log"; fail "cmake build"; }
needs_islets_so "$build/cmake/downstream_shared" yes
expect_output "$build/cmake/downstream_shared"
needs_islets_so "$build/cmake/downstream_static" no
expect_output "$build/cmake/downstream_static"

echo "=== CMake refuses an incompatible version"
mkdir -p "$build/v2"
printf 'cmake_minimum_required(VERSION 3.16)\nproject(v C)\nfind_package(islets 1.0 REQUIRED)\n' \
    > "$build/v2/CMakeLists.txt"
if cmake -S "$build/v2" -B "$build/v2/b" -DCMAKE_PREFIX_PATH="$prefix" > "$build/v2.log" 2>&1; then
    fail "find_package(islets 1.0) accepted islets 0.x"
fi
tr -s ' \n' ' ' < "$build/v2.log" | grep -q 'compatible with requested version "1.0"' ||
    { cat "$build/v2.log"; fail "refused, but not for its version"; }
echo "find_package(islets 1.0) is refused"

echo "install: ok"
