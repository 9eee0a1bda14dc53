#!/usr/bin/env bash
# Fails when include/islets.h differs from what cbindgen generates from ffi/src now.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
"$root/c_tests/gen_header.sh" "$tmp"
if ! diff -u "$root/include/islets.h" "$tmp"; then
    echo "check_header: include/islets.h is stale: run c_tests/gen_header.sh and commit it" >&2
    exit 1
fi
echo "check_header: include/islets.h is fresh"
