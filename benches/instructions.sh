#!/usr/bin/env bash
# Instructions per JSON write of the `/solve {}` answer (201 samples), load-independent:
# callgrind of N + 1 writes minus callgrind of 1 write, divided by N. Usage:
#   bash benches/instructions.sh [N]        (default 20; needs valgrind)
# Prints one line per writer of examples/serialize_loop.rs (WRITERS="writer request" for some).
set -euo pipefail
n=${1:-20}
cd "$(dirname "$0")/.."
cargo build --locked --release --example serialize_loop >&2
bin=${CARGO_TARGET_DIR:-target}/release/examples/serialize_loop
count() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1 >/dev/null |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
for writer in ${WRITERS:-writer serde_json zmij request}; do
    one=$(count "$writer" 1)
    many=$(count "$writer" $((n + 1)))
    echo "$writer: $(( (many - one) / n )) instructions per write"
done
