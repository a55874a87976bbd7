#!/usr/bin/env bash
# Builds the binary the suites run and prints its path (run from the repository's root):
# the test build's, Cargo.toml's dev profile (its solver and wire crate optimised), or the
# profile SUITES_PROFILE names (`suites` for an optimised one). Used by .ci/schemathesis.sh,
# .ci/doc-examples.sh and deploy/test/rolling-restart.sh.
set -euo pipefail
profile="${SUITES_PROFILE:-dev}"
cargo build --profile "$profile" --locked --bin double-support >&2
dir="$profile"
if [ "$profile" = dev ]; then dir=debug; fi
echo "${CARGO_TARGET_DIR:-target}/$dir/double-support"
