#!/usr/bin/env bash
# A rolling restart behind a real load balancer, on loopback: HAProxy (deploy/haproxy/haproxy.cfg)
# in front of three replicas of the test build's binary (SUITES_PROFILE picks another
# profile), under a steady mixed load. The restart must
# lose no request; a SIGKILL afterwards may lose at most the requests in flight (figure printed).
# See deploy/test/rolling_restart.py for the phases. Installs HAProxy (Debian's package) if it is
# missing, builds that binary (shared with the other suites), and takes about 15 s.
#
#   bash deploy/test/rolling-restart.sh                  # what CI runs
#   bash deploy/test/rolling-restart.sh --rounds 8       # more restarts in a row
#   bash deploy/test/rolling-restart.sh --grace 0        # the old behaviour, losses reported only
set -euo pipefail
cd "$(dirname "$0")/../.."

if ! command -v haproxy >/dev/null 2>&1; then
  echo "== installing haproxy"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends haproxy
fi

# The test build's binary, as .ci/schemathesis.sh's (.ci/suites-binary.sh): built once, reused.
binary="$(bash .ci/suites-binary.sh)"

echo "== rolling restart behind $(haproxy -v | head -n 1)"
exec python3 deploy/test/rolling_restart.py --binary "$binary" "$@"
