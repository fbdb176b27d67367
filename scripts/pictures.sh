#!/usr/bin/env bash
# Regenerates the pictures the README and docs/figures.md show, with the fixed-point core:
#   docs/img/phong-demo.png     the demo (`phong-sim` with no arguments): one 16 x 8 sphere
#                               under the faceted, Warnock, Gouraud and Phong models
#   docs/img/figures/*.png      the thesis' figures (`phong-sim figure NAME`); the README
#                               shows 1.8, 1.10, 4.7, 4.12 and A2.1, docs/figures.md all
# Usage: scripts/pictures.sh [FIGURE...]   (no names: every figure, as `figure all`)
# Then look at the pictures that changed before committing them (git status docs/img).
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --release -q -p phong-sim
sim() { cargo run --release -q -p phong-sim -- "$@"; }

mkdir -p docs/img/figures
# The demo writes phong-demo.png in the current folder.
(cd docs/img && sim)

if [ "$#" -eq 0 ]; then
    sim figure all -o docs/img/figures
else
    for name in "$@"; do
        sim figure "$name" -o docs/img/figures
    done
fi
