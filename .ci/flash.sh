#!/usr/bin/env bash
# The flash size of the core (issue #27): builds the no_std cdylib of .ci/flash (one
# exported function calling `islets::triangulate_into`, options from the caller; opt-level
# "s", LTO, one codegen unit, panic = "abort", x86-64), with the firmware setting
# `compact` (README, "Features"), in two configurations and fails when the `.text` of
# either is above its limit:
# - minimal: `default-features = false` (neither `resolve` nor `refine`): at most 64 KiB;
# - everything: every stage of the core (`resolve` and `refine`; `alloc`, `check` and
#   `parallel` are not firmware's): at most 128 KiB.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
probe="$root/.ci/flash"
MINIMAL_LIMIT=$((64 * 1024))
FULL_LIMIT=$((128 * 1024))

# The `.text` bytes of the probe built with `$@` (cargo arguments).
text_bytes() {
    cargo build --release --quiet --manifest-path "$probe/Cargo.toml" "$@" >&2
    size -A "$probe/target/release/libislets_flash.so" | awk '$1 == ".text" { print $2 }'
}

failed=0
check() {
    local name="$1" bytes="$2" limit="$3"
    awk -v n="$name" -v b="$bytes" -v l="$limit" \
        'BEGIN { printf "%-10s .text %7d bytes (%5.1f KiB), limit %d KiB\n", n, b, b / 1024, l / 1024 }'
    if [ "$bytes" -gt "$limit" ]; then
        echo "FAIL: $name is above its limit"
        failed=1
    fi
}
minimal="$(text_bytes --features compact)"
full="$(text_bytes --features full,compact)"
check minimal "$minimal" "$MINIMAL_LIMIT"
check everything "$full" "$FULL_LIMIT"
exit "$failed"
