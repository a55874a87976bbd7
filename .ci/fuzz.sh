#!/usr/bin/env bash
# The fuzz targets of fuzz/ (cargo-fuzz, libFuzzer) built and run for a bounded time: at most
# FUZZ_BUDGET seconds (default 360) from the end of cargo-fuzz's install, the build included; what the
# build leaves is shared equally by the four targets (decode, solve, gait, fit). With a nightly toolchain `cargo +nightly fuzz`
# (AddressSanitizer), else the stable one with RUSTC_BOOTSTRAP=1 and no sanitizer (`-s none`).
# Seeds: tests/corpus/ for `decode` (replayed by `cargo test`, tests/it/fuzz_corpus.rs), and
# fuzz/seeds/<target>/ for the structured targets `solve`, `gait` and `fit`; what a run adds goes
# to target/fuzz-corpus/, not the repository.
# A crash fails the run and names its input; TESTING.md says how it becomes a regression test.
set -euo pipefail
cd "$(dirname "$0")/.."
budget=${FUZZ_BUDGET:-360}

# The tool's install (once per machine; the workflow caches it) is not part of the budget.
if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz --locked
fi
started=$(date +%s)
if cargo +nightly --version >/dev/null 2>&1; then
  fuzz=(cargo +nightly fuzz)
  sanitizer=()
else
  fuzz=(env RUSTC_BOOTSTRAP=1 cargo fuzz)
  sanitizer=(-s none)
fi

echo "== fuzz: build (${fuzz[*]} build ${sanitizer[*]})"
"${fuzz[@]}" build "${sanitizer[@]}"
built=$(date +%s)
left=$((budget - (built - started)))
targets=4
# Each target gets a quarter of what is left, less 10 s each for start-up and exit (cargo fuzz
# run checks the build), at least 20 s.
each=$(((left - 10 * targets) / targets))
if [ "$each" -lt 20 ]; then each=20; fi
echo "== fuzz: built in $((built - started)) s; ${each} s per target"

mkdir -p target/fuzz-corpus/decode target/fuzz-corpus/solve target/fuzz-corpus/gait \
  target/fuzz-corpus/fit
run() {
  local target=$1 timeout=$2 status=0
  shift 2
  echo "== fuzz: $target for ${each} s"
  "${fuzz[@]}" run "${sanitizer[@]}" "$target" "target/fuzz-corpus/$target" "$@" -- \
    -max_total_time="$each" -timeout="$timeout" -print_final_stats=1 \
    >"target/fuzz-$target.log" 2>&1 || status=$?
  grep -E '^(#[0-9]+[[:space:]]+(INITED|DONE))|^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)|panicked|SUMMARY|Test unit written' \
    "target/fuzz-$target.log" || true
  if [ "$status" -ne 0 ]; then
    tail -n 40 "target/fuzz-$target.log" >&2
    echo "fuzz: $target failed (exit $status): its input is under fuzz/artifacts/$target/;" \
      "make it a regression test (TESTING.md, Fuzzing)" >&2
    exit 1
  fi
}
run decode 10 tests/corpus
run solve 20 fuzz/seeds/solve
run gait 20 fuzz/seeds/gait
run fit 30 fuzz/seeds/fit
echo "== fuzz: done in $(( $(date +%s) - started )) s"
