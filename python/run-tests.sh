#!/usr/bin/env bash
# The Python package's tests, from nothing: a fresh virtual environment, `pip install ./python`
# (maturin builds the extension with the debug profile, whose solver and wire crate Cargo.toml
# optimises, sharing the test build's artifacts) with the pinned test dependencies, the
# project's binary for the command-line and HTTP comparisons, clippy on the extension (which the
# workspace's default members leave out), then pytest, which also runs docs/python.md.
#
#   python/run-tests.sh                 # everything
#   python/run-tests.sh -k walkthrough  # arguments go to pytest
#
# PYTHON picks the interpreter (default python3, >= 3.9); the venv is made under the cargo target
# directory ($CARGO_TARGET_DIR or ./target) and replaced on every run.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
venv="$target/python-test-venv"
python="${PYTHON:-python3}"

echo "== python: binary and lint" >&2
cargo build --locked --bin double-support
cargo clippy --locked -p double-support-python --all-targets -- -D warnings
# The extension stands on the wire crate (without its optional parts) and the solver: no HTTP, no schemas (ARCHITECTURE.md).
if cargo tree --locked -p double-support-python -e normal --prefix none | grep -E '^(axum|tokio|utoipa|hyper|tower|arrow-[a-z]*) '; then
    echo "python/: the extension must not depend on the service's crates (above)" >&2
    exit 1
fi

echo "== python: fresh venv at $venv" >&2
rm -rf "$venv"
"$python" -m venv "$venv"
MATURIN_PEP517_ARGS="--profile dev" "$venv/bin/python" -m pip install --quiet \
    --disable-pip-version-check -r python/requirements-test.txt "./python[pandas,client,dask]"

echo "== python: pytest" >&2
export DOUBLE_SUPPORT_BIN="$target/debug/double-support"
# From tests/, by pytest's own script (not `python -m`, which would put the working directory
# first on sys.path): the tests import the installed package, never python/double_support.
cd "$root/python/tests"
exec "$venv/bin/pytest" -q -p no:cacheprovider "$@"
