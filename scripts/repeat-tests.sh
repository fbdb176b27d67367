#!/usr/bin/env bash
# Runs the README's test command N times (default 10) and checks that every run passes and
# lists the same tests with the same outcomes: the suite is deterministic (fixed seeds), so
# any difference between runs is a bug. Prints one line per run and a summary.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-10}
out=target/repeat-tests
mkdir -p "$out"
cargo test --workspace --locked --no-run -q 2>/dev/null
for i in $(seq 1 "$runs"); do
    start=$(date +%s)
    status=0
    cargo test --workspace --locked -q -- --test-threads=2 --format=terse >"$out/run-$i.log" 2>&1 || status=$?
    # The outcome of every test, sorted: "name ... ok" lines from the libtest output.
    cargo test --workspace --locked -q -- --list 2>/dev/null | sort >"$out/list-$i.txt"
    passed=$(grep -Eo '[0-9]+ passed' "$out/run-$i.log" | awk '{s += $1} END {print s + 0}')
    failed=$(grep -Eo '[0-9]+ failed' "$out/run-$i.log" | awk '{s += $1} END {print s + 0}')
    echo "run $i: exit $status, $passed passed, $failed failed, $(( $(date +%s) - start )) s"
    [ "$status" -eq 0 ] || { echo "run $i failed; see $out/run-$i.log" >&2; exit 1; }
    if [ "$i" -gt 1 ] && ! cmp -s "$out/list-1.txt" "$out/list-$i.txt"; then
        echo "run $i listed other tests than run 1" >&2; exit 1
    fi
    echo "$passed" >"$out/passed-$i.txt"
    if [ "$i" -gt 1 ] && ! cmp -s "$out/passed-1.txt" "$out/passed-$i.txt"; then
        echo "run $i passed a different number of tests than run 1" >&2; exit 1
    fi
done
echo "$runs runs: all passed, the same $(cat "$out/passed-1.txt") tests each time"
