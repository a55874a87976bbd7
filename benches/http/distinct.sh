#!/usr/bin/env bash
# Uncached /solve throughput, every request distinct (solve_distinct.lua), against the release
# binary: one run with the default cache and one with `--cache-bytes 0`, each on a fresh service,
# each the command of BENCHMARKS.md:
#   wrk -t1 -c8 -d10s --latency -s benches/http/solve_distinct.lua http://127.0.0.1:8080/solve
# Usage: [PORT=8080] bash benches/http/distinct.sh [ROUNDS] (default 1; the rows alternate cache
# on / off; PORT when 8080 is taken; BIN=path/to/double-support to measure another build, e.g.
# one of the commit before this branch, without building).
# Prints the load average before each run, wrk's summary and the service's CPU seconds.
set -euo pipefail
rounds=${1:-1}
port=${PORT:-8080}
cd "$(dirname "$0")/../.."
if [ -z "${BIN:-}" ]; then
    cargo build --locked --release --bin double-support >&2
fi
bin=${BIN:-${CARGO_TARGET_DIR:-target}/release/double-support}
run() {
    local label=$1
    shift
    RUST_LOG=warn "$bin" serve --bind 127.0.0.1:$port --shutdown-grace 0 "$@" >/dev/null &
    local pid=$!
    for _ in $(seq 100); do
        curl -sf http://127.0.0.1:$port/healthz >/dev/null && break
        sleep 0.05
    done
    echo "== $label ($*) load average: $(cut -d' ' -f1-3 /proc/loadavg)"
    wrk -t1 -c8 -d10s --latency -s benches/http/solve_distinct.lua http://127.0.0.1:$port/solve |
        grep -E 'Requests/sec|Latency  |50%|99%|requests in|Non-2xx'
    local ticks
    ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat")
    echo "service CPU: $(awk -v t="$ticks" -v hz="$(getconf CLK_TCK)" 'BEGIN {printf "%.2f s", t / hz}')"
    kill -TERM "$pid"
    wait "$pid" || true
}
for _ in $(seq "$rounds"); do
    run "cache on"
    run "cache off" --cache-bytes 0
done
