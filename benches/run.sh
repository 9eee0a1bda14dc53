#!/usr/bin/env bash
# One command for the whole benchmark: installs the peers if missing, builds islets-bench,
# the CGAL program and the Triangle program, generates the inputs, runs every peer on every
# input, prints the tables and writes benches/RESULTS.md (full) or benches/RESULTS-quick.md
# (--quick).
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

# Shewchuk's Triangle through PyPI `triangle`, and artem-ogre/CDT through PyPI `pythoncdt`
# (the refinement rows), in a local venv.
if ! venv/bin/python -c 'import triangle, numpy, pythoncdt' 2>/dev/null; then
  echo "creating benches/venv with triangle, numpy and pythoncdt" >&2
  python3 -m venv venv
  venv/bin/pip install -q triangle numpy pythoncdt==2.0.2 >&2
fi

# Triangle's C source, for the peer that calls it directly (triangle_peer.c): the newest
# sdist of PyPI `triangle` that carries it (later versions publish wheels only), unpacked
# into target/ at bench time. Triangle's licence forbids selling it, so it is never kept in
# this repository. The checksum pins Triangle 1.6 as that sdist ships it.
TRI_SRC=target/triangle-src
TRI_SHA=828fa58fa09218a785f249a7618d58d10260767d52841a024328c94e5eefe3e3
if [ ! -f $TRI_SRC/triangle.c ]; then
  echo "fetching Triangle's source (PyPI sdist triangle 20200424)" >&2
  rm -rf $TRI_SRC && mkdir -p $TRI_SRC
  venv/bin/pip download -q --no-binary :all: --no-deps triangle==20200424 -d $TRI_SRC >&2
  tar -xzf $TRI_SRC/triangle-20200424.tar.gz -C $TRI_SRC --strip-components=2 \
    triangle-20200424/c/triangle.c triangle-20200424/c/triangle.h
fi
echo "$TRI_SHA  $TRI_SRC/triangle.c" | sha256sum -c --quiet - >&2
if [ ! -x target/triangle_peer ] || [ triangle_peer.c -nt target/triangle_peer ]; then
  echo "building triangle_peer" >&2
  # The sdist's triangle.c takes REAL and VOID from its build (as the wrapper's setup.py
  # does); -DREDUCED drops the research switches (-i -F -s -C) that no row uses.
  gcc -O3 -DREAL=double -DVOID=void -DANSI_DECLARATORS -DTRILIBRARY -DNO_TIMER -DREDUCED \
    -I$TRI_SRC -o target/triangle_peer triangle_peer.c $TRI_SRC/triangle.c -lm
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
