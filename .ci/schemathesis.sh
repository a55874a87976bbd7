#!/usr/bin/env bash
# Property-based API testing against the spec: schemathesis (PyPI, major version 4) runs every
# check it has against the binary's own /openapi.json, with a fixed seed and a bounded
# number of examples per operation. Fails on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

SEED="${SCHEMATHESIS_SEED:-20240606}"
EXAMPLES="${SCHEMATHESIS_EXAMPLES:-60}"

if ! python3 -c 'import schemathesis, sys; sys.exit(int(schemathesis.__version__.split(".")[0]) != 4)' 2>/dev/null; then
  python3 -m pip install --quiet --disable-pip-version-check 'schemathesis>=4,<5'
fi

# The test build's binary (.ci/suites-binary.sh; SUITES_PROFILE=suites for an optimised one).
binary="$(bash .ci/suites-binary.sh)"
log="$(mktemp)"
out="$(mktemp)"
# The work capacity raised: the fair shares count a study's evaluations as its work, and the
# contract is tested here, not the admission (tests/it/fairness.rs does that).
"$binary" --bind 127.0.0.1:0 --log-format json \
  --work-capacity 1000000 >"$out" 2>"$log" &
pid=$!
cleanup() { kill -TERM "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -f "$log" "$out"; }
trap cleanup EXIT

address=""
for _ in $(seq 1 100); do
  address="$(sed -n 's|^listening on http://||p' "$out" | head -n 1)"
  [ -n "$address" ] && curl -fsS "http://$address/healthz" >/dev/null 2>&1 && break
  sleep 0.1
done
[ -n "$address" ] || { echo "the server did not start"; cat "$log"; exit 1; }
echo "== schemathesis $(python3 -c 'import schemathesis; print(schemathesis.__version__)') against http://$address (seed $SEED, $EXAMPLES examples per operation)"

status=0
SCHEMATHESIS_HOOKS=.ci/schemathesis_hooks.py schemathesis --config-file .ci/schemathesis.toml run "http://$address/openapi.json" \
  --checks all \
  --seed "$SEED" \
  --max-examples "$EXAMPLES" \
  --generation-database none \
  --workers 2 \
  --request-timeout 30 \
  --no-color || status=$?

if grep -q '"level":"ERROR"' "$log"; then
  echo "== the server logged errors during the run:"
  grep '"level":"ERROR"' "$log" | head -n 20
  status=1
fi
exit "$status"
