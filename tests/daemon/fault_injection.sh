#!/usr/bin/env bash
# The fault-injection suite (fault_injection.py) against the real motioncued over UDP
# multicast on lo; adds the multicast route on lo when it is missing (as udp_integration.sh).
#   fault_injection.sh BUILD_DIR SOURCE_DIR [--case NAME ...]
set -euo pipefail
build=$1
src=$2
shift 2
python="$src/.venv/bin/python"
[[ -x "$python" ]] || { echo "missing $python: scripts/setup.sh creates the venv with lcm==1.5.3"; exit 1; }
routes=$(ip route show table all)
if ! grep -qE "^(multicast )?224\.0\.0\.0/4 dev lo" <<<"$routes"; then
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo=sudo
  echo "adding the multicast route: ip route add 224.0.0.0/4 dev lo"
  $sudo ip route add 224.0.0.0/4 dev lo
fi
exec "$python" "$src/tests/daemon/fault_injection.py" "$build" "$src" "$@"
