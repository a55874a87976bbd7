#!/usr/bin/env bash
# Compares the solver's answers at two commits on the inputs of solver/examples/compare_dump.rs
# (the bench's 2000-point sweep and random inputs): no case may change between a DSP and none,
# durations and roots within 1e-9 relative, every work figure within 1e-7 of the case's largest
# work figure, the other summary figures within 1e-7 relative.
#
#     benches/compare_solvers.sh main [HEAD] [CASES]
#
# Each commit is checked out in a temporary worktree; compare_dump.rs is taken from the working
# tree for both, so that the same inputs are asked. Builds in $CARGO_TARGET_DIR (default
# /tmp/compare-target).
set -euo pipefail
base=${1:?base commit}
head=${2:-HEAD}
cases=${3:-3000}
root=$(git rev-parse --show-toplevel)
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/tmp/compare-target}
out=$(mktemp -d)
for rev in "$base" "$head"; do
    tree="$out/tree"
    git -C "$root" worktree add --quiet --detach "$tree" "$rev"
    cp "$root/solver/examples/compare_dump.rs" "$tree/solver/examples/compare_dump.rs"
    (cd "$tree" && cargo build --quiet --release --locked -p double-support-solver --example compare_dump)
    "$CARGO_TARGET_DIR/release/examples/compare_dump" "$cases" > "$out/$(echo "$rev" | tr / _).txt"
    git -C "$root" worktree remove --force "$tree"
done
python3 "$root/benches/compare_dumps.py" "$out/$(echo "$base" | tr / _).txt" "$out/$(echo "$head" | tr / _).txt"
