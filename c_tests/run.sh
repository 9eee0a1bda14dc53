#!/usr/bin/env bash
# Builds libislets in release, checks the header is fresh and the ABI matches its
# snapshot, then builds and runs every C test: the API tests under ASan/UBSan and under
# valgrind, the threads test under ASan/UBSan, the no-malloc test, the out-of-memory
# test, the README example (checked against README.md), the CGAL cross-check, and the
# install test (cargo-c into a temporary prefix, a downstream program through pkg-config
# and CMake).
# Needs: cargo, cargo-c, gcc, g++, valgrind, cmake, pkg-config, python3, CGAL 5.5 headers
# (see c_tests/apt-packages.txt; .ci/run installs all of them).
# Usage: c_tests/run.sh [DATA_DIR]   (default $ISLETS_DATA, else tests/data)
# Exits non-zero if anything fails; every step runs even after an earlier failure.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-${ISLETS_DATA:-$root/tests/data}}"
build="$root/c_tests/build"
mkdir -p "$build"
cd "$root"

failures=()
step() { echo; echo "=== $*"; }
record() { # record NAME STATUS
    if [ "$2" -ne 0 ]; then failures+=("$1"); echo "--- $1: FAILED"; else echo "--- $1: ok"; fi
}

step "cargo build -p islets-ffi --release"
cargo build -p islets-ffi --release || { echo "build failed"; exit 1; }
lib="$root/target/release"
# The system libraries a Rust staticlib needs (rustc --print native-static-libs).
native="-lgcc_s -lutil -lrt -lpthread -lm -ldl -lc"

step "header is fresh"
"$root/c_tests/check_header.sh"; record header $?

step "ABI matches c_tests/abi.txt"
python3 "$root/c_tests/abi_check.py"; record abi $?

step "ABI check catches a break (a status renumbered, a field inserted, a fixed struct grown, under one SONAME) and takes a struct grown at its end"
rc=0
abi_edit() { # abi_edit SED_EDIT: prints abi_check's verdict on the edited header
    sed "$1" "$root/include/islets.h" > "$build/abi_edited.h"
    ISLETS_ABI_HEADER="$build/abi_edited.h" python3 "$root/c_tests/abi_check.py"
}
for edit in 's/ISLETS_PANIC = 900/ISLETS_PANIC = 905/' \
    's/^    size_t steiner_capacity;/    size_t steiner_capacity;\n    uint32_t extra;\n    uint32_t extra2;/' \
    's/^    char message\[ISLETS_MESSAGE_BYTES\];/    char message[ISLETS_MESSAGE_BYTES];\n    size_t extra;/'; do
    out="$(abi_edit "$edit")"
    if [ $? -ne 0 ] && grep -q "broke under the same SONAME" <<< "$out"; then
        echo "caught: $edit"
    else
        echo "not caught: $edit"; rc=1
    fi
done
# islets_options grown at its end (after its last field), as the policy allows: an
# addition to record with --update, not a break.
edit='s/^    size_t crossing_capacity;/    size_t crossing_capacity;\n    size_t extra;/'
out="$(abi_edit "$edit")"
if [ $? -ne 0 ] && grep -q "grown at its end: struct islets_options" <<< "$out" &&
    ! grep -q "broke under the same SONAME" <<< "$out"; then
    echo "an addition: $edit"
else
    echo "not taken as an addition: $edit"; echo "$out"; rc=1
fi
record abi_break_caught $rc

CFLAGS="-std=c99 -Wall -Wextra -Werror -pedantic -I$root/include"

step "test_api under ASan/UBSan (static lib)"
gcc $CFLAGS -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined \
    -fno-omit-frame-pointer "$root/c_tests/test_api.c" "$lib/libislets.a" $native \
    -o "$build/test_api_asan" &&
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$build/test_api_asan"
record test_api_asan $?

step "test_api under valgrind (release, static lib)"
gcc $CFLAGS -O2 -g "$root/c_tests/test_api.c" "$lib/libislets.a" $native \
    -o "$build/test_api" &&
    valgrind -q --error-exitcode=1 --leak-check=full \
        --errors-for-leak-kinds=definite,indirect,possible --show-leak-kinds=definite,indirect,possible \
        "$build/test_api"
record test_api_valgrind $?

step "test_threads under ASan/UBSan (static lib): options.threads on 120 000 points, both paths"
gcc $CFLAGS -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined \
    -fno-omit-frame-pointer "$root/c_tests/test_threads.c" "$lib/libislets.a" $native \
    -o "$build/test_threads_asan" &&
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$build/test_threads_asan"
record test_threads_asan $?

step "test_no_malloc (allocator wrapped)"
wrap="-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free"
wrap="$wrap,--wrap=posix_memalign,--wrap=aligned_alloc,--wrap=memalign"
gcc $CFLAGS -O2 "$root/c_tests/test_no_malloc.c" "$lib/libislets.a" $wrap $native \
    -o "$build/test_no_malloc" && "$build/test_no_malloc"
record test_no_malloc $?

step "test_oom (address space limited: ISLETS_OUT_OF_MEMORY, no abort)"
gcc $CFLAGS -O2 "$root/c_tests/test_oom.c" "$lib/libislets.a" $native -o "$build/test_oom" &&
    "$build/test_oom"
record test_oom $?

step "README example (shared lib)"
rc=0
if [ -f "$root/README.md" ] && grep -q '^<!-- c-example -->' "$root/README.md"; then
    # The ```c block between the markers must be c_tests/readme_example.c, exactly.
    awk '/^<!-- c-example -->/{on=1; next} /^<!-- \/c-example -->/{on=0} on' "$root/README.md" |
        awk '/^```c[[:space:]]*$/{inb=1; next} /^```[[:space:]]*$/{if (inb) exit} inb' \
            > "$build/readme_block.c"
    if ! diff -u "$root/c_tests/readme_example.c" "$build/readme_block.c"; then
        echo "README.md's C example differs from c_tests/readme_example.c"
        rc=1
    else
        echo "README.md's C example is c_tests/readme_example.c"
    fi
else
    echo "README.md has no <!-- c-example --> block yet: compiling c_tests/readme_example.c only"
fi
if gcc $CFLAGS "$root/c_tests/readme_example.c" -L"$lib" -lislets -Wl,-rpath,"$lib" \
    -o "$build/readme_example"; then
    out="$("$build/readme_example")"; ex=$?
    echo "$out"
    [ $ex -eq 0 ] && [ "$out" = "8 triangles" ] || rc=1
else
    rc=1
fi
record readme_example $rc

step "CGAL cross-check"
if [ -d "$data" ]; then
    echo "data: $data"
else
    echo "data folder $data not found: generated cases only"
    data=""
fi
g++ -std=c++17 -O2 -Wall -Wextra -Werror -I"$root/include" "$root/c_tests/cgal_check.cpp" \
    "$lib/libislets.a" -lgmp -lmpfr $native -o "$build/cgal_check" &&
    "$build/cgal_check" $data
record cgal_check $?
step "CGAL cross-check, crossing constraints (#10)"; python3 "$root/c_tests/cgal_crossings.py"; record cgal_crossings $?

step "install: cargo cinstall, then pkg-config (shared, --static) and CMake downstream builds"
bash "$root/c_tests/install.sh"; record install $?

echo
if [ ${#failures[@]} -eq 0 ]; then
    echo "run.sh: all C tests passed"
    exit 0
fi
echo "run.sh: FAILED: ${failures[*]}"
exit 1
