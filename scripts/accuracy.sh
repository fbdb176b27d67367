#!/usr/bin/env bash
# The accuracy batch run before a change lands: the README's "Error budgets", "Stress" and
# "Public-API stress" figures, each with the per-piece loop choice on and off.
#
#   scripts/accuracy.sh OUTDIR [STRESS_CASES] [API_CASES]
#
# Writes one log per run into OUTDIR (budgets-on.txt, budgets-off.txt, stress-*.txt,
# stress-api.txt) and prints their summary lines. The budgets tables are deterministic, so
# two commits whose pictures are bit-identical give byte-identical budgets logs: compare
# OUTDIR with the same run on the commit before (`diff -r`). Defaults: 200 000 stress cases
# per tier and choice, 1 000 000 API cases (about 40 min on two cores).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/accuracy.sh OUTDIR [STRESS_CASES] [API_CASES]}
stress_cases=${2:-200000}
api_cases=${3:-1000000}
mkdir -p "$out"

cargo build -q --release --locked -p phong-sim
cargo build -q --profile stress --locked -p phong-sim
release=target/release/phong-sim
stress=target/stress/phong-sim

for choice in on off; do
    "$release" budgets --loop-choice "$choice" >"$out/budgets-$choice.txt"
    echo "budgets, loop choice $choice: $(tail -n 1 "$out/budgets-$choice.txt")"
done

for tier in exact fast; do
    for choice in on off; do
        log="$out/stress-$tier-$choice.txt"
        "$stress" stress --cases "$stress_cases" --tier "$tier" --loop-choice "$choice" >"$log"
        echo "stress $tier, loop choice $choice: $(tail -n 1 "$log")"
    done
done

"$stress" stress-api --cases "$api_cases" >"$out/stress-api.txt"
echo "stress-api: $(tail -n 1 "$out/stress-api.txt")"
