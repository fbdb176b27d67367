#!/usr/bin/env bash
# Whether a change of the core's arithmetic changed any picture: renders every scene file in
# the repository (the fuzz seeds and the test models) under every model, in both tiers, with
# the working tree's `phong-sim` and with REV's (built in a temporary worktree), and compares
# the PNGs byte for byte. Prints one line per picture that differs and a summary; exits 1 if
# any differs. Manual, not in CI: the budgets tables (`scripts/accuracy.sh`, byte-identical
# for the same pictures) and `firmware/bench.sh`'s checksums cover the built-in scenes.
#
#   scripts/compare-pictures.sh d0f77e3
set -euo pipefail
cd "$(dirname "$0")/.."
rev=${1:?usage: scripts/compare-pictures.sh REV}
tmp=$(mktemp -d)
trap 'git worktree remove --force "$tmp/old" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT

git worktree add --detach -q "$tmp/old" "$rev"
(cd "$tmp/old" && cargo build -q --release --locked -p phong-sim)
cargo build -q --release --locked -p phong-sim
old="$tmp/old/target/release/phong-sim" new=target/release/phong-sim

scenes=(fuzz/seeds/scene_json/*.json host-sim/tests/data/models/*.json)
same=0 differ=0
for scene in "${scenes[@]}"; do
    for shading in faceted warnock gouraud phong; do
        for tier in fast exact; do
            name="$(basename "$scene" .json)-$shading-$tier"
            "$old" render "$scene" --shading "$shading" --tier "$tier" -o "$tmp/$name-old.png" >/dev/null
            "$new" render "$scene" --shading "$shading" --tier "$tier" -o "$tmp/$name-new.png" >/dev/null
            if cmp -s "$tmp/$name-old.png" "$tmp/$name-new.png"; then
                same=$((same + 1))
            else
                differ=$((differ + 1))
                echo "differs: $scene $shading $tier"
            fi
        done
    done
done
echo "$((same + differ)) pictures: $same the same as $rev's, $differ different"
[ "$differ" -eq 0 ]
