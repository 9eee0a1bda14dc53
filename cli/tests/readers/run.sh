#!/usr/bin/env bash
# The outputs of `islets` checked by independent readers: laspy (LAS/LAZ written for the
# reader tests), Python's XML parser (LandXML), rasterio and GDAL's gdal_grid (GeoTIFF),
# the Khronos glTF validator and trimesh (glb), and Debian's Chromium (the HTML view).
# From anywhere: `bash cli/tests/readers/run.sh`. Makes cli/tests/readers/.venv and
# node_modules/ (pinned in requirements.txt and package-lock.json), builds the release
# binary, then runs pytest here. Needs Debian's chromium and gdal-bin, and Node.js with npm.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
cd "$here"
step() { printf '\n== %s (%ss)\n' "$1" "$SECONDS"; }

step "venv (requirements.txt)"
python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check --no-input -r requirements.txt

step "npm ci (package-lock.json)"
npm ci --no-audit --no-fund --loglevel=error

step "release binary"
(cd "$root" && cargo build --release --quiet -p islets-cli)

step "pytest"
export ISLETS_BIN="$root/target/release/islets"
status=0
.venv/bin/pytest -p no:cacheprovider -q . || status=$?
if [ "$status" -eq 5 ]; then
    echo "pytest collected no tests" >&2
    exit 1
fi
exit "$status"
