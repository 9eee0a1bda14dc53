#!/usr/bin/env bash
# Regenerates include/islets.h from ffi/src with cbindgen 0.29.x (installing 0.29.4 if
# no 0.29 cbindgen is on PATH). Usage: c_tests/gen_header.sh [OUTPUT] (default: the
# committed include/islets.h).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/include/islets.h}"
want_minor="0.29."
export PATH="$HOME/.cargo/bin:$PATH"
if ! cbindgen --version 2>/dev/null | grep -q "^cbindgen $want_minor"; then
    echo "gen_header: installing cbindgen 0.29.4" >&2
    cargo install cbindgen --version 0.29.4 --locked >&2
fi
cd "$root/ffi"
# cbindgen parses only ffi/ (parse_deps = false); warnings about the core's types are
# expected and harmless, errors are not.
cbindgen --quiet --config cbindgen.toml --output "$out" .
