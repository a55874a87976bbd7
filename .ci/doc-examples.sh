#!/usr/bin/env bash
# Every example of README.md and docs/*.md — the console commands (curl against the service, the
# command line) with what they print, and the ```json answers under them — run against the
# debug binary (the test build's; SUITES_PROFILE=suites for an optimised one) and compared in
# full, `…` standing for what a document leaves out
# (docs/refresh_examples.py says exactly how). The examples that run Python need the package and
# run in python/run-tests.sh (python/tests/test_doc_examples.py). When the figures move,
# `python3 docs/refresh_examples.py` rewrites them all (add `--python target/python-test-venv/bin/python`
# for the Python ones).
set -euo pipefail
cd "$(dirname "$0")/.."

# The test build's binary, as .ci/schemathesis.sh's (.ci/suites-binary.sh).
binary="$(bash .ci/suites-binary.sh)"
# The examples pipe answers through jq.
if ! command -v jq >/dev/null 2>&1; then
  sudo=""; [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get update -qq && $sudo apt-get install -y -qq jq >/dev/null
fi
echo "== the documents' examples against $binary"
python3 docs/refresh_examples.py --check --binary "$binary"
