#!/usr/bin/env bash
# Builds every fuzz target, replays the regressions, and runs each target briefly from the
# seed corpus. Exits non-zero on the first crash, panic, leak, timeout or out-of-memory
# (libFuzzer's own exit status).
#
#   bash fuzz/smoke.sh                        # CI: a fixed seed and a fixed number of runs
#   SMOKE_SEED=0 SMOKE_SECONDS=600 bash fuzz/smoke.sh   # explore: a random seed, 10 min each
#
# By default the run is the same every time (seed 1, a fixed number of inputs per target,
# about 15 s each here), so CI's verdict belongs to the change and not to a draw: a bug a
# random run finds is kept in regressions/ and fixed, then replayed by every run. Set
# SMOKE_SEED=0 for a random seed, and SMOKE_SECONDS for a time limit instead of the count.
#
# Needs the nightly toolchain and cargo-fuzz (installed here when missing). Works with no
# terminal; the fuzz corpus goes to a temporary directory, crashes to fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")"

seed="${SMOKE_SEED:-1}"
seconds="${SMOKE_SECONDS:-}"
# Inputs per target for the fixed run: about 15 s each on this project's 2-core machine.
runs_for() {
    case "$1" in
        core) echo 3000 ;;
        ffi) echo 12000 ;;
        poly) echo 45000 ;;
        landxml) echo 50000 ;;
        las) echo 14000 ;;
        *) echo 120000 ;;
    esac
}
if ! rustup toolchain list | grep -q '^nightly'; then
    rustup toolchain install nightly --profile minimal
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi

targets=$(cargo +nightly fuzz list)
cargo +nightly fuzz build -O

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
# Known crashers stay here until fixed (one input per bug, named for it); each must pass.
for t in $targets; do
    [ -d "regressions/$t" ] || continue
    echo "== replay regressions/$t"
    if ! cargo +nightly fuzz run -O "$t" "regressions/$t" -- -runs=0 -rss_limit_mb=2048 \
        >"$work/$t.replay.log" 2>&1; then
        status=1
        echo "!! a regression input of $t fails:"
        grep -E -A8 'panicked at|ERROR: libFuzzer|SUMMARY' "$work/$t.replay.log" | head -40
    fi
done
for t in $targets; do
    mkdir -p "$work/$t" "seeds/$t"
    if [ -n "$seconds" ]; then
        limit="-max_total_time=$seconds"
    else
        limit="-runs=$(runs_for "$t")"
    fi
    echo "== fuzz $t (seed $seed, ${limit#-})"
    if cargo +nightly fuzz run -O "$t" "$work/$t" "seeds/$t" -- \
        -seed="$seed" "$limit" -timeout=20 -rss_limit_mb=2048 \
        -print_final_stats=1 >"$work/$t.log" 2>&1; then
        grep -E '^(Done|stat::number_of_executed_units)' "$work/$t.log" || true
    else
        status=1
        echo "!! fuzz target $t failed:"
        grep -E -A8 'panicked at|ERROR: libFuzzer|SUMMARY' "$work/$t.log" | head -40 || tail -40 "$work/$t.log"
        grep -E 'Test unit written to' "$work/$t.log" || true
    fi
done
exit "$status"
