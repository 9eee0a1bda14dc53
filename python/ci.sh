#!/usr/bin/env bash
# CI for the Python package, from the repository root: `bash python/ci.sh`.
# Fresh machine, as root, no terminal: makes python/.venv, installs the pinned test
# dependencies, builds the wheel (maturin, release), installs it, runs cargo fmt, clippy
# and the Rust status test for python/, then pytest. Any failure fails the script.
set -euo pipefail
cd "$(dirname "$0")"          # python/
PY=${PYTHON:-python3}
VENV=.venv
MANIFEST=Cargo.toml

step() { printf '\n== %s (%ss)\n' "$1" "$SECONDS"; }

step "venv and test dependencies"
"$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-input \
    maturin==1.16.0 numpy==2.4.6 shapely==2.2.0 geopandas==1.2.1 pytest==9.2.0 \
    laspy==2.7.0 lazrs==0.8.2

step "wheel (maturin build --release)"
rm -rf target/wheels
"$VENV/bin/maturin" build --release --locked --quiet -o target/wheels \
    --interpreter "$VENV/bin/python"
wheels=(target/wheels/islets-*.whl)
[ "${#wheels[@]}" -eq 1 ] || { echo "expected one wheel, got: ${wheels[*]}" >&2; exit 1; }
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-input \
    --force-reinstall --no-deps "${wheels[0]}"

# --release and the extension-module feature, as maturin builds it: the proc macros and
# build scripts compiled for the wheel are reused.
CARGO_FLAGS=(--manifest-path "$MANIFEST" --release --locked --features pyo3/extension-module)

step "cargo fmt --check"
cargo fmt --manifest-path "$MANIFEST" --check

step "cargo clippy"
cargo clippy "${CARGO_FLAGS[@]}" --all-targets --quiet -- -D warnings

step "cargo test (status names against include/islets.h)"
cargo test "${CARGO_FLAGS[@]}" --quiet

step "pytest"
# From outside python/, so that `import islets` is the installed wheel, not the sources.
cd tests
status=0
"../$VENV/bin/pytest" -p no:cacheprovider -q . || status=$?
if [ "$status" -eq 5 ]; then
    echo "pytest collected no tests" >&2
    exit 1
fi
[ "$status" -eq 0 ] || exit "$status"
step "done"
