#!/usr/bin/env bash
# Compares the solver's answers at two commits on the inputs of solver/examples/compare_dump.rs
# (the bench's 2000-point sweep and random inputs), by benches/compare_dumps.py: no case may
# change between a DSP and none; at rtol <= 1e-9 (the sweep, the cases at the defaults) durations
# and roots within 1e-9 relative and every work figure within 1e-7 of the case's largest; at
# looser tolerances durations within 10 rtol.
#
#     benches/compare_solvers.sh main [HEAD] [CASES]
#
# Each commit is checked out in a temporary worktree; compare_dump.rs is taken from the working
# tree for both, so that the same inputs are asked. Each builds in its own directory under
# $CARGO_TARGET_DIR (default /tmp/compare-target): two worktrees of one workspace must not share
# a target directory, whose freshness checks go by the files' times.
set -euo pipefail
base=${1:?base commit}
head=${2:-HEAD}
cases=${3:-3000}
root=$(git rev-parse --show-toplevel)
targets=${CARGO_TARGET_DIR:-/tmp/compare-target}
out=$(mktemp -d)
n=0
for rev in "$base" "$head"; do
    n=$((n + 1))
    export CARGO_TARGET_DIR="$targets/rev-$n"
    tree="$out/tree"
    git -C "$root" worktree add --quiet --detach "$tree" "$rev"
    cp "$root/solver/examples/compare_dump.rs" "$tree/solver/examples/compare_dump.rs"
    (cd "$tree" && cargo build --quiet --release --locked -p double-support-solver --example compare_dump)
    "$CARGO_TARGET_DIR/release/examples/compare_dump" "$cases" > "$out/$(echo "$rev" | tr / _).txt"
    git -C "$root" worktree remove --force "$tree"
done
python3 "$root/benches/compare_dumps.py" "$out/$(echo "$base" | tr / _).txt" "$out/$(echo "$head" | tr / _).txt"
