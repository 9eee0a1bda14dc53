#!/usr/bin/env bash
# Proof that two git revisions of islets make the same meshes at the same cost: builds
# each revision in a git worktree of its own, writes every mesh of both on the same
# inputs and compares the files byte for byte, and counts the instructions (valgrind
# cachegrind, Ir) of a representative subset. Prints a markdown table; exits 1 if any
# mesh differs (or a run fails at one revision only), 2 on a usage or build error.
#
#   bash benches/compare_revisions.sh OLD_REV NEW_REV [--out FILE] [--clean] [--keep-meshes]
#
#   --out FILE      also write the report (the table and its legend) to FILE
#   --clean         remove both worktrees (and their builds) at the end; by default they
#                   stay under benches/target/revs/<sha> and the next run reuses them
#   --keep-meshes   keep every mesh dump; by default only the ones that differ are kept
#
# Everything lives in benches/target/revs/ of the repository this script is in (ignored
# by git): <sha>/ a detached worktree per revision (its own target/ and benches/target/:
# the two builds share nothing), inputs/ the inputs, meshes/{old,new}/ the dumps,
# cachegrind/ the valgrind outputs. The caller's work tree is not touched.
#
# Builds, per revision, from that revision's source and with its own Cargo.toml profiles:
#   islets-bench   cargo build --release --manifest-path benches/Cargo.toml  (as run.sh)
#   islets (CLI)   cargo build --release -p islets-cli
# The inputs are generated once, by OLD's `islets-bench gen` with bench.py's seed (1).
#
# What is compared, per input and peer mode of `islets-bench run`:
#   islets, islets_threads    these peers write no mesh, so the command line writes it:
#                             `islets triangulate IN.poly --threads 1|2 --out .node --out .ele`
#                             (IN.poly: the ISLB input with the same points, rings and
#                             breaklines); both files byte for byte
#   islets_into               the no-alloc path writes no mesh at any revision and has no
#                             command line: its counts (points, triangles, added points)
#                             from `islets-bench run islets_into IN 1`
#   islets_refine{,_petal,_farthest}   `islets-bench run MODE IN 1 MESH`: the MESH file
#                             (ISLM0001: every vertex and triangle) byte for byte
# A dump that differs is kept and described (compare_revisions.py diff): the same vertices
# and triangles in another order, or how many differ. Instruction counts: `valgrind
# --tool=cachegrind --cache-sim=no islets-bench run MODE IN 1` on a subset (CG below), one
# call per revision, the whole process (reading the input included).
set -euo pipefail

prog="compare_revisions"
die() {
  echo "$prog: error: $*" >&2
  exit 2
}
log() { echo "$prog: $*" >&2; }
usage() {
  sed -n '/^#   bash/,/^#   --keep/p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit "${1:-2}"
}

# ---- arguments -------------------------------------------------------------------------
OUT=""
CLEAN=0
KEEP_MESHES=0
revs=()
while [ $# -gt 0 ]; do
  case "$1" in
  --out)
    [ $# -ge 2 ] || die "--out needs a FILE"
    OUT="$2"
    shift 2
    ;;
  --out=*)
    OUT="${1#--out=}"
    shift
    ;;
  --clean)
    CLEAN=1
    shift
    ;;
  --keep-meshes)
    KEEP_MESHES=1
    shift
    ;;
  -h | --help) usage 0 ;;
  -*) die "unknown option $1 (see --help)" ;;
  *)
    revs+=("$1")
    shift
    ;;
  esac
done
[ "${#revs[@]}" -eq 2 ] || {
  echo "$prog: error: give exactly two revisions, OLD_REV and NEW_REV" >&2
  usage 2
}
if [ -n "$OUT" ]; then
  # An absolute path now: the script changes directory later.
  case "$OUT" in /*) ;; *) OUT="$PWD/$OUT" ;; esac
  [ -d "$(dirname "$OUT")" ] || die "--out $OUT: no directory $(dirname "$OUT")"
fi

for tool in git cargo valgrind python3 cmp flock; do
  command -v "$tool" >/dev/null 2>&1 || die "$tool is not installed (needed here)"
done

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
HELPER="$HERE/compare_revisions.py"
[ -f "$HELPER" ] || die "$HELPER is missing (it comes with this script)"
ROOT="$(git -C "$HERE" rev-parse --show-toplevel 2>/dev/null)" ||
  die "$HERE is not inside a git work tree"
REVS="$ROOT/benches/target/revs"

resolve() { # resolve REV -> full sha of the commit
  git -C "$ROOT" rev-parse --verify --quiet "$1^{commit}" ||
    die "'$1' is not a commit of the repository at $ROOT"
}
OLD_SHA="$(resolve "${revs[0]}")"
NEW_SHA="$(resolve "${revs[1]}")"
describe() { git -C "$ROOT" log -1 --format='%h %cs %s' "$1" | cut -c1-100; }

mkdir -p "$REVS"
exec 9>"$REVS/.lock"
flock -n 9 || die "another compare_revisions run is using $REVS (lock $REVS/.lock)"

START=$SECONDS
WORK="$(mktemp -d "$REVS/run.XXXXXX")"
cleanup() {
  rm -rf -- "$WORK"
  if [ "$CLEAN" = 1 ]; then
    for sha in "$OLD_SHA" "$NEW_SHA"; do
      if [ -d "$REVS/$sha" ]; then
        git -C "$ROOT" worktree remove --force "$REVS/$sha" 2>/dev/null || rm -rf -- "${REVS:?}/$sha"
      fi
    done
    git -C "$ROOT" worktree prune
  fi
}
trap cleanup EXIT

# ---- worktrees and builds --------------------------------------------------------------
worktree() { # worktree SHA: a clean detached worktree of SHA at $REVS/SHA
  local sha="$1" wt="$REVS/$1" top
  git -C "$ROOT" worktree prune
  top="$(git -C "$wt" rev-parse --show-toplevel 2>/dev/null || true)"
  if [ -d "$wt" ] && [ "$top" = "$wt" ]; then
    log "reusing the worktree $wt"
    git -C "$wt" checkout -q --detach "$sha"
    git -C "$wt" reset -q --hard "$sha"
    git -C "$wt" clean -q -f -d # untracked files go; ignored ones (target/) stay
  else
    if [ -e "$wt" ]; then
      log "removing $wt: not a worktree of $ROOT"
      rm -rf -- "$wt"
    fi
    git -C "$ROOT" worktree add -q --detach "$wt" "$sha" ||
      die "git worktree add $wt $sha failed"
  fi
  [ "$(git -C "$wt" rev-parse HEAD)" = "$sha" ] || die "$wt is not at $sha"
}

build() { # build SHA: islets-bench and the CLI of that revision, from its own source
  local sha="$1" wt="$REVS/$1" blog="$WORK/build-$1.log"
  log "building ${sha:0:7}: islets-bench (release, lto; benches/Cargo.toml) and islets-cli (release)"
  # No CARGO_TARGET_DIR: each worktree builds into its own target directories.
  if ! env -u CARGO_TARGET_DIR cargo build --release --quiet \
    --manifest-path "$wt/benches/Cargo.toml" >"$blog" 2>&1; then
    tail -n 40 "$blog" >&2
    die "building islets-bench at ${sha:0:7} failed (log above)"
  fi
  if ! env -u CARGO_TARGET_DIR cargo build --release --quiet -p islets-cli \
    --manifest-path "$wt/Cargo.toml" >>"$blog" 2>&1; then
    tail -n 40 "$blog" >&2
    die "building islets-cli at ${sha:0:7} failed (log above)"
  fi
  [ -x "$wt/benches/target/release/islets-bench" ] || die "no islets-bench after building ${sha:0:7}"
  [ -x "$wt/target/release/islets" ] || die "no islets CLI after building ${sha:0:7}"
}

worktree "$OLD_SHA"
build "$OLD_SHA"
if [ "$NEW_SHA" != "$OLD_SHA" ]; then
  worktree "$NEW_SHA"
  build "$NEW_SHA"
fi
bench_of() { echo "$REVS/$1/benches/target/release/islets-bench"; }
cli_of() { echo "$REVS/$1/target/release/islets"; }
OLD_BENCH="$(bench_of "$OLD_SHA")"

# ---- inputs (bench.py's generators and seed, generated once by OLD) ---------------------
INPUTS="$REVS/inputs"
rm -rf -- "$INPUTS"
mkdir -p "$INPUTS"
NAMES=()
REFINE=()
gen() { # gen NAME GEN-ARGS...: NAME.islb by OLD's islets-bench, NAME.poly for the CLI
  local name="$1"
  shift
  "$OLD_BENCH" gen "$@" "$INPUTS/$name.islb" 2>>"$WORK/gen.log" ||
    die "islets-bench gen $* failed at ${OLD_SHA:0:7}: $(tail -n 1 "$WORK/gen.log")"
  python3 "$HELPER" poly "$INPUTS/$name.islb" "$INPUTS/$name.poly"
  NAMES+=("$name")
}
log "generating the inputs into $INPUTS"
gen rand_n100000_k1000 random 100000 1000 1
gen rand_n1000000_k1000 random 1000000 1000 1
gen lake_n1000000 lake 1000000 1
gen crossings_n100000_k1000 crossings 100000 1000 1
gen lattice_300x300 lattice 300
gen lakes_n20000_k300 lakes 20000 300 1
REFINE+=(lakes_n20000_k300)
# GSHHG: bench.py's files and folder ($ISLETS_DATA/gshhg_basemap, else tests/data's) at
# OLD, and the CLI's bundled data when it is not one of them byte for byte.
OLD_WT="$REVS/$OLD_SHA"
GSHHG="${ISLETS_DATA:-$OLD_WT/tests/data}/gshhg_basemap"
[ -d "$GSHHG" ] || die "no GSHHG folder $GSHHG (set ISLETS_DATA to the folder holding gshhg_basemap/)"
polys=()
for f in baltic_islands_l australia_l africa_l world_c north_america_l; do
  p="$GSHHG/$f.poly"
  [ -f "$p" ] || die "$p is missing"
  gen "gshhg_$f" poly "$p"
  polys+=("$p")
  case "$f" in world_c) ;; *) REFINE+=("gshhg_$f") ;; esac
done
for p in "$OLD_WT"/cli/data/*.poly; do
  [ -f "$p" ] || continue
  dup=""
  for q in "${polys[@]}"; do cmp -s "$p" "$q" && dup="$q"; done
  if [ -n "$dup" ]; then
    log "cli/data/$(basename "$p") is $dup byte for byte: compared once"
  else
    gen "cli_$(basename "$p" .poly)" poly "$p"
  fi
done

PLAIN_MODES=(islets islets_threads islets_into)
REFINE_MODES=(islets_refine islets_refine_petal islets_refine_farthest)
# The cachegrind subset: INPUT:MODE, one call each.
CG=(rand_n100000_k1000:islets gshhg_north_america_l:islets lakes_n20000_k300:islets_refine
  crossings_n100000_k1000:islets lattice_300x300:islets)

is_refine() {
  local x
  for x in "${REFINE[@]}"; do [ "$x" = "$1" ] && return 0; done
  return 1
}
modes_of() {
  echo "${PLAIN_MODES[@]}"
  if is_refine "$1"; then echo "${REFINE_MODES[@]}"; fi
}
files_of() { # files_of INPUT MODE: the dump files of one run, relative to a side's folder
  case "$2" in
  islets | islets_threads) echo "$1.$2.node $1.$2.ele" ;;
  islets_into) echo "$1.$2.counts" ;;
  *) echo "$1.$2.islm" ;;
  esac
}
compared_of() {
  case "$1" in
  islets) echo "cli --threads 1: .node+.ele" ;;
  islets_threads) echo "cli --threads 2: .node+.ele" ;;
  islets_into) echo "bench counts" ;;
  *) echo "bench MESH" ;;
  esac
}

# ---- the meshes of one side ------------------------------------------------------------
MESHES="$REVS/meshes"
rm -rf -- "$MESHES"
declare -A ERR # "side|input|mode" -> the failure's message
dump() { # dump SIDE SHA INPUT MODE
  local side="$1" sha="$2" name="$3" mode="$4" d="$MESHES/$1" bench cli elog
  bench="$(bench_of "$sha")"
  cli="$(cli_of "$sha")"
  elog="$WORK/$side.$name.$mode.err"
  local ok=1
  case "$mode" in
  islets | islets_threads)
    local t=1
    [ "$mode" = islets_threads ] && t=2
    "$cli" triangulate "$INPUTS/$name.poly" --threads "$t" --quiet \
      --out "$d/$name.$mode.node" --out "$d/$name.$mode.ele" 2>"$elog" || ok=0
    ;;
  islets_into)
    if "$bench" run islets_into "$INPUTS/$name.islb" 1 >"$WORK/$side.$name.$mode.json" 2>"$elog"; then
      python3 "$HELPER" counts "$WORK/$side.$name.$mode.json" "$d/$name.$mode.counts" 2>>"$elog" || ok=0
    else
      ok=0
    fi
    ;;
  *)
    "$bench" run "$mode" "$INPUTS/$name.islb" 1 "$d/$name.$mode.islm" \
      >"$WORK/$side.$name.$mode.json" 2>"$elog" || ok=0
    if [ "$ok" = 1 ] && [ ! -s "$d/$name.$mode.islm" ]; then
      echo "islets-bench run $mode wrote no MESH file" >>"$elog"
      ok=0
    fi
    ;;
  esac
  if [ "$ok" = 0 ]; then
    ERR["$side|$name|$mode"]="$(grep -v '^$' "$elog" | tail -n 1 | cut -c1-120 | tr '\t|' '  ')"
    log "  $side ${sha:0:7} $name $mode FAILED: ${ERR["$side|$name|$mode"]}"
  fi
}

for side in old new; do
  if [ "$side" = old ]; then sha="$OLD_SHA"; else sha="$NEW_SHA"; fi
  mkdir -p "$MESHES/$side"
  log "writing the meshes of $side (${sha:0:7}) into $MESHES/$side"
  for name in "${NAMES[@]}"; do
    for mode in $(modes_of "$name"); do dump "$side" "$sha" "$name" "$mode"; done
  done
done

# ---- instruction counts ----------------------------------------------------------------
CGDIR="$REVS/cachegrind"
rm -rf -- "$CGDIR"
mkdir -p "$CGDIR"
declare -A IR # "side|input|mode" -> Ir, or "error"
for item in "${CG[@]}"; do
  name="${item%%:*}"
  mode="${item#*:}"
  for side in old new; do
    if [ "$side" = old ]; then sha="$OLD_SHA"; else sha="$NEW_SHA"; fi
    log "cachegrind: $side ${sha:0:7} $name $mode"
    out="$CGDIR/$side.$name.$mode.out"
    if valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$out" \
      "$(bench_of "$sha")" run "$mode" "$INPUTS/$name.islb" 1 \
      >"$CGDIR/$side.$name.$mode.json" 2>"$CGDIR/$side.$name.$mode.log"; then
      IR["$side|$name|$mode"]="$(python3 "$HELPER" ir "$out")"
    else
      IR["$side|$name|$mode"]="error"
      log "  valgrind failed, see $CGDIR/$side.$name.$mode.log"
    fi
  done
done

# ---- comparison and report -------------------------------------------------------------
ROWS="$WORK/rows.tsv"
: >"$ROWS"
DIFFER=0
for name in "${NAMES[@]}"; do
  for mode in $(modes_of "$name"); do
    read -r -a files <<<"$(files_of "$name" "$mode")"
    old_files=("${files[@]/#/$MESHES/old/}")
    new_files=("${files[@]/#/$MESHES/new/}")
    e_old="${ERR["old|$name|$mode"]:-}"
    e_new="${ERR["new|$name|$mode"]:-}"
    if [ -n "$e_old" ] && [ -n "$e_new" ]; then
      same="no"
      note="fails at both: $e_new"
    elif [ -n "$e_old" ] || [ -n "$e_new" ]; then
      same="no"
      if [ -n "$e_old" ]; then note="old fails: $e_old"; else note="new fails: $e_new"; fi
    else
      same="yes"
      for i in "${!files[@]}"; do
        cmp -s "${old_files[$i]}" "${new_files[$i]}" || same="no"
      done
      if [ "$same" = yes ]; then
        note="$(python3 "$HELPER" info "${old_files[@]}")"
        [ "$KEEP_MESHES" = 1 ] || rm -f -- "${old_files[@]}" "${new_files[@]}"
      else
        note="$(python3 "$HELPER" diff "${old_files[@]}" -- "${new_files[@]}")"
      fi
    fi
    [ "$same" = yes ] || DIFFER=$((DIFFER + 1))
    ir_old="${IR["old|$name|$mode"]:-}"
    ir_new="${IR["new|$name|$mode"]:-}"
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$mode" "$(compared_of "$mode")" \
      "$same" "$note" "$ir_old" "$ir_new" >>"$ROWS"
  done
done
# A cachegrind item outside the mesh rows would be lost from the table: none is.
for item in "${CG[@]}"; do
  tab=$'\t'
  grep -q "^${item%%:*}${tab}${item#*:}${tab}" "$ROWS" || die "cachegrind item $item has no row"
done

ELAPSED=$((SECONDS - START))
REPORT="$WORK/report.md"
{
  echo "# compare_revisions: $(describe "$OLD_SHA" | cut -d' ' -f1) vs $(describe "$NEW_SHA" | cut -d' ' -f1)"
  echo
  echo "- OLD: $(describe "$OLD_SHA")"
  echo "- NEW: $(describe "$NEW_SHA")"
  echo "- $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(rustc --version 2>/dev/null || echo rustc ?), $(valgrind --version)"
  echo
  python3 "$HELPER" table "$ROWS"
  echo
  echo "compared: \`cli --threads N\`: \`islets triangulate IN.poly --threads N --out .node --out .ele\`" \
    "(the bench peers islets and islets_threads write no mesh), both files byte for byte;" \
    "\`bench MESH\`: \`islets-bench run MODE IN 1 MESH\`, the ISLM0001 file byte for byte;" \
    "\`bench counts\`: points, triangles and added points of \`islets-bench run islets_into IN 1\`" \
    "(the no-alloc path has no mesh writer). Ir: instructions of the whole" \
    "\`islets-bench run MODE IN 1\` process under \`valgrind --tool=cachegrind --cache-sim=no\`," \
    "ratio NEW/OLD (two runs of one binary differ by a few hundred instructions)." \
    "Note: v, t are vertices (input and added points) and triangles; for a mesh that differs," \
    "whether its vertices and its triangles (by index, or by their corners' coordinates when" \
    "the vertex lists differ) are the same in another order."
  echo
  total=$(wc -l <"$ROWS")
  if [ "$DIFFER" = 0 ]; then
    echo "All $total meshes identical. Run took $((ELAPSED / 60))m$(printf '%02d' $((ELAPSED % 60)))s."
  else
    echo "$DIFFER of $total meshes differ (the dumps that differ are kept in \`benches/target/revs/meshes/{old,new}\`)." \
      "Run took $((ELAPSED / 60))m$(printf '%02d' $((ELAPSED % 60)))s."
  fi
} >"$REPORT"
cat "$REPORT"
if [ -n "$OUT" ]; then
  cp -- "$REPORT" "$OUT"
  log "wrote $OUT"
fi
if [ "$DIFFER" != 0 ]; then
  log "$DIFFER mesh(es) differ between ${OLD_SHA:0:7} and ${NEW_SHA:0:7}"
  exit 1
fi
