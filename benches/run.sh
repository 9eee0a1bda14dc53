#!/usr/bin/env bash
# One command for the whole benchmark: installs the peers if missing, builds islets-bench
# and the CGAL program, generates the inputs, runs every peer on every input, prints the
# tables and writes benches/RESULTS.md (full) or benches/RESULTS-quick.md (--quick).
#
#   bash benches/run.sh --quick     small sizes, under 2 minutes once built
#   bash benches/run.sh             the full matrix (about 30 minutes on 2 cores)
#
# Other options go to bench.py (--peers, --skip-peers, --only, --reps, --timeout, --out).
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$HERE"
mkdir -p target

# CGAL 5.5 (header-only, with GMP/MPFR for the exact fallback of the predicates).
if [ ! -f /usr/include/CGAL/Constrained_Delaunay_triangulation_2.h ]; then
  echo "installing libcgal-dev" >&2
  if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libcgal-dev >&2
fi

# Shewchuk's Triangle through PyPI `triangle`, in a local venv.
if ! venv/bin/python -c 'import triangle, numpy' 2>/dev/null; then
  echo "creating benches/venv with triangle and numpy" >&2
  python3 -m venv venv
  venv/bin/pip install -q triangle numpy >&2
fi

echo "building islets-bench (release, lto)" >&2
cargo build --release --quiet --manifest-path "$HERE/Cargo.toml"

if [ ! -x target/cgal_cdt ] || [ cgal_cdt.cpp -nt target/cgal_cdt ]; then
  echo "building cgal_cdt" >&2
  g++ -O3 -DNDEBUG -DCGAL_NDEBUG -std=c++17 -o target/cgal_cdt cgal_cdt.cpp -lgmp -lmpfr
fi

# The OPENBLAS_* variables some machines set slow numpy down; Triangle does not use BLAS,
# but the wrapper's numpy copies run in the timed call, so unset them for the peers.
unset OPENBLAS_CORETYPE OPENBLAS_L2_SIZE || true
exec python3 "$HERE/bench.py" --command "bash benches/run.sh $*" "$@"
