#!/usr/bin/env bash
# The example answers in README.md and docs/guide.md are this build's: each request shown is
# posted to the release binary and every number of its answer compared with the one printed
# (docs/refresh_examples.py --check). When the solver's figures move, refresh them with
# `python3 docs/refresh_examples.py --url …` against a running service.
set -euo pipefail
cd "$(dirname "$0")/.."

# The same build command as the Dockerfile (shared with .ci/schemathesis.sh).
cargo build --release --locked --bin double-support
out="$(mktemp)"
"${CARGO_TARGET_DIR:-target}/release/double-support" --bind 127.0.0.1:0 >"$out" 2>/dev/null &
pid=$!
cleanup() { kill -TERM "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -f "$out"; }
trap cleanup EXIT

address=""
for _ in $(seq 1 100); do
  address="$(sed -n 's|^listening on http://||p' "$out" | head -n 1)"
  [ -n "$address" ] && curl -fsS "http://$address/healthz" >/dev/null 2>&1 && break
  sleep 0.1
done
[ -n "$address" ] || { echo "the server did not start"; exit 1; }
echo "== the documents' example answers against http://$address"
python3 docs/refresh_examples.py --check --url "http://$address"
echo "every example number is this build's"
