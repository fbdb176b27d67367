#!/usr/bin/env bash
# The host benchmark report: times every variant (the core's models, tiers and pixel formats;
# the f32 version of the same algorithm with std and micromath maths; euc; the f64 reference)
# on the benchmark scenes in one run, measures their errors against the f64 reference, and
# rewrites the generated section of docs/benchmarks.md and docs/img/pareto.png.
#
#   scripts/bench-host.sh                      # about 10 s of timing
#   scripts/bench-host.sh --budget-ms 40       # lighter; other flags: see src/bin/bench-host.rs
#   LTO=fat scripts/bench-host.sh              # another profile (stated in the report)
#   scripts/bench-host.sh --instructions [SCENE [VARIANT...]]   # callgrind counts per pixel
#
# The criterion benchmarks of the same code: cargo bench --bench shading
set -euo pipefail
cd "$(dirname "$0")/.."

# Pin the profile the figures are stated for (these are Cargo's release defaults).
export CARGO_PROFILE_RELEASE_OPT_LEVEL="${OPT_LEVEL:-3}"
export CARGO_PROFILE_RELEASE_LTO="${LTO:-false}"
export CARGO_PROFILE_RELEASE_CODEGEN_UNITS="${CODEGEN_UNITS:-16}"
profile="release profile (opt-level ${CARGO_PROFILE_RELEASE_OPT_LEVEL}, lto ${CARGO_PROFILE_RELEASE_LTO}, codegen-units ${CARGO_PROFILE_RELEASE_CODEGEN_UNITS}, overflow-checks off), x86-64 baseline target"
cpu="$(lscpu 2>/dev/null | sed -n 's/^Model name:[[:space:]]*//p' | head -n 1)"
rev="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
git diff --quiet HEAD -- core host-sim src 2>/dev/null || rev="$rev + uncommitted changes"
profile="$profile; source $rev"

if [ "${1:-}" = "--instructions" ]; then
    # Deterministic instruction and (simulated) branch-miss counts per pixel, by callgrind:
    #   scripts/bench-host.sh --instructions [SCENE [VARIANT...]]
    # Per pixel = (run of 10 frames - run of 0 frames) / 10 / pixels per frame, so set-up and
    # the picture pass are not counted. Builds with line tables into target/callgrind, so
    # `callgrind_annotate --auto=yes target/callgrind/out/SCENE.VARIANT.10.out` shows where they go.
    command -v valgrind >/dev/null || { echo "needs valgrind (apt-get install valgrind)" >&2; exit 1; }
    shift
    scene="${1:-demo-sphere-240}"
    [ $# -gt 0 ] && shift
    if [ $# -gt 0 ]; then variants=("$@"); else
        variants=(core-gouraud-rgb888 core-phong-exact-rgb888 core-phong-fast-rgb888
                  core-gouraud-rgb565 core-phong-fast-rgb565 core-gouraud-gray8 core-phong-fast-gray8
                  f32-std-gamma-powf f32-std-gamma-table f32-micromath-gamma-powf euc-0.5-f32-std)
    fi
    export CARGO_TARGET_DIR=target/callgrind CARGO_PROFILE_RELEASE_DEBUG=line-tables-only
    cargo build --quiet --release -p phong-tests --bin bench-host
    out=target/callgrind/out
    mkdir -p "$out"
    echo "$scene, $profile, line tables; callgrind --branch-sim=yes (a simulated predictor)"
    echo "| variant | instructions/px | cond. branches/px | mispredicted/px | instructions/triangle |"
    echo "|---|---|---|---|---|"
    for v in "${variants[@]}"; do
        for f in 0 10; do
            valgrind --tool=callgrind --branch-sim=yes --callgrind-out-file="$out/$scene.$v.$f.out" \
                target/callgrind/release/bench-host --only "$v" --scene "$scene" --frames "$f" \
                >"$out/$scene.$v.$f.txt" 2>&1
        done
        px="$(sed -n 's/.* frames of \([0-9]*\) px.*/\1/p' "$out/$scene.$v.10.txt")"
        tri="$(sed -n 's/.* px, \([0-9]*\) triangles.*/\1/p' "$out/$scene.$v.10.txt")"
        awk -v v="$v" -v px="$px" -v tri="$tri" '
            /^events:/ { for (i = 2; i <= NF; i++) name[i] = $i }
            /^summary:/ { for (i = 2; i <= NF; i++) val[FILENAME, name[i]] = $i; files[++n] = FILENAME }
            END {
                a = files[1]; b = files[2]; d = 10 * px
                printf "| %s | %.1f | %.1f | %.2f | %.0f |\n", v,
                    (val[b, "Ir"] - val[a, "Ir"]) / d, (val[b, "Bc"] - val[a, "Bc"]) / d,
                    (val[b, "Bcm"] - val[a, "Bcm"]) / d, (val[b, "Ir"] - val[a, "Ir"]) / (10 * tri)
            }' "$out/$scene.$v.0.out" "$out/$scene.$v.10.out"
    done
    exit 0
fi

cargo run --quiet --release -p phong-tests --bin bench-host -- \
    --cpu "${cpu:-unknown CPU}" --profile-note "$profile" \
    --doc docs/benchmarks.md --plot docs/img/pareto.png "$@"
