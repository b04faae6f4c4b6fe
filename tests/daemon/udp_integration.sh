#!/usr/bin/env bash
# motioncued over real UDP multicast on the loopback interface (ttl=0), driven by the
# Python client, recorded by lcm-logger, stopped with SIGTERM while engaged, and the log
# replayed by `motioncue replay --lcm-log`, which must reproduce every logged command.
#   udp_integration.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
python="$src/.venv/bin/python"
[[ -x "$python" ]] || { echo "missing $python: scripts/setup.sh creates the venv with lcm==1.5.3"; exit 1; }

# Multicast needs a route on lo (ttl=0 keeps the traffic on this host). The table is read
# into a variable first: `ip route | grep -q` under pipefail fails when grep's early exit
# gives ip a SIGPIPE, and the route would then be "added" twice.
routes=$(ip route show table all)
if ! grep -qE "^(multicast )?224\.0\.0\.0/4 dev lo" <<<"$routes"; then
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo=sudo
  echo "adding the multicast route: ip route add 224.0.0.0/4 dev lo"
  $sudo ip route add 224.0.0.0/4 dev lo
fi
port=$((20000 + RANDOM % 20000))
url="udpm://239.255.76.67:$port?ttl=0"
echo "LCM $url"

# The daemon's configuration: the shipped one with `deadline_misses_to_fault` set per run.
# This test runs on shared, loaded machines, where the scheduler can keep the daemon (and
# the client that stalls it) off the CPU for tens of milliseconds: run 1 allows 2000
# missed deadlines in a row (2 s; its 12 ms stall must NOT fault, whatever load adds to
# it), run 2 faults after 30 (its 60 ms stall always exceeds that, load only adds to it).
daemon_config() {  # daemon_config MISSES -> path of a config file
  local f="$work/motioncue_$1.toml"
  sed -e "s#^\(platform\|cueing\|vehicle\|servo\) = \"#\1 = \"$src/config/#" \
      -e "s|^deadline_misses_to_fault = .*|deadline_misses_to_fault = $1|" "$src/config/motioncue.toml" >"$f"
  grep -q "^deadline_misses_to_fault = $1\$" "$f" || { echo "could not set deadline_misses_to_fault in $f"; exit 1; }
  echo "$f"
}
config1=$(daemon_config 2000)
config2=$(daemon_config 30)

amax=$(awk -F'= ' '/^leg_acceleration_max_mps2/{print $2+0}' "$src/config/platforms/default.toml")
park=$(awk -F'= ' '/^park_length_m/{print $2+0}' "$src/config/motioncue.toml")
lcm-logger --lcm-url="$url" -f "$work/traffic.lcm" >/dev/null 2>&1 &
logger=$!
# The motion base: its legs follow the commands, it publishes their lengths (the daemon,
# startup "feedback", commands nothing before it has them) and checks every step.
mkfifo "$work/base_in"
"$python" "$src/tests/daemon/base_simulator.py" --port "$port" --types "$build/generated/python" --start-length "$park" \
  --velocity-max "$(awk -F'= ' '/^leg_velocity_max_mps/{print $2+0}' "$src/config/platforms/default.toml")" \
  --length-min "$(awk -F'= ' '/^leg_length_min_m/{print $2+0}' "$src/config/platforms/default.toml")" \
  --length-max "$(awk -F'= ' '/^leg_length_max_m/{print $2+0}' "$src/config/platforms/default.toml")" \
  <"$work/base_in" >"$work/base.out" &
base=$!
exec 3>"$work/base_in"
"$build/bin/motioncued" --config "$config1" --lcm-url "$url" >"$work/daemon.log" 2>&1 &
daemon=$!
sleep 0.5

lmin=$(awk -F'= ' '/^leg_length_min_m/{print $2+0}' "$src/config/platforms/default.toml")
lmax=$(awk -F'= ' '/^leg_length_max_m/{print $2+0}' "$src/config/platforms/default.toml")
margin=$(awk -F'= ' '/^stroke_margin_m/{print $2+0}' "$src/config/motioncue.toml")
vmax=$(awk -F'= ' '/^leg_velocity_max_mps/{print $2+0}' "$src/config/platforms/default.toml")
limits=(--length-min "$(awk "BEGIN{print $lmin + $margin}")" --length-max "$(awk "BEGIN{print $lmax - $margin}")"
        --velocity-max "$vmax" --acceleration-max "$amax")
# Run 1: a 12 ms stall while engaged (counted, nothing jumps), then SIGTERM while engaged.
set +e
"$python" "$src/tests/daemon/case1_client.py" --url "$url" --types "$build/generated/python" --seconds 6 \
  "${limits[@]}" --stall-pid "$daemon" --stall-ms 12 --sigterm-pid "$daemon"
client=$?
set -e

set +e
wait "$daemon"
daemon_rc=$?
set -e
sleep 0.3
kill -INT "$logger" 2>/dev/null || true
wait "$logger" 2>/dev/null || true
echo "--- daemon log"
cat "$work/daemon.log"
[[ $client -eq 0 ]] || { echo "the client's checks failed"; exit 1; }
[[ $daemon_rc -eq 0 ]] || { echo "motioncued exited with $daemon_rc after SIGTERM (expected 0)"; exit 1; }
grep -q "final status published" "$work/daemon.log" || { echo "no final status"; exit 1; }

echo "--- run 2: a 60 ms stall (60 deadlines missed in a row) faults and parks"
"$build/bin/motioncued" --config "$config2" --lcm-url "$url" >"$work/daemon2.log" 2>&1 &
daemon2=$!
sleep 0.5
set +e
"$python" "$src/tests/daemon/case1_client.py" --url "$url" --types "$build/generated/python" --seconds 6 \
  "${limits[@]}" --stall-pid "$daemon2" --stall-ms 60 --expect-fault
client2=$?
kill -TERM "$daemon2"
wait "$daemon2"
daemon2_rc=$?
set -e
cat "$work/daemon2.log"
[[ $client2 -eq 0 ]] || { echo "run 2: the client's checks failed"; exit 1; }
[[ $daemon2_rc -eq 0 ]] || { echo "run 2: motioncued exited with $daemon2_rc (expected 0)"; exit 1; }
grep -q "FAULT latched: deadline_misses" "$work/daemon2.log" || { echo "run 2: no deadline-miss fault"; exit 1; }
exec 3>&-
wait "$base"
echo "--- the base simulator (both runs): $(tail -1 "$work/base.out")"
"$python" -c 'import json,sys; s=json.loads(open(sys.argv[1]).read().splitlines()[-1]); sys.exit(0 if s["commands"] > 2000 and not s["steps_over_limit"] and not s["out_of_range"] else 1)' "$work/base.out" \
  || { echo "the base saw a step over v_max*dt or a length out of range"; exit 1; }

echo "--- replaying the log of run 1"
"$build/bin/motioncue" replay --lcm-log "$work/traffic.lcm" --out "$work/replay" --no-figures --quiet | tee "$work/replay.txt"
grep -q "reproduced (all within 1e-9)" "$work/replay.txt"
[[ -f "$work/replay/summary.json" ]]
echo "--- run 3: the MPC cueing (its solves in the daemon's worker thread), then its log replayed"
# The same client on config/motioncue_mpc.toml; the base parks itself here (startup = "park").
# The replay solves inline; while no solve was late, it must reproduce every logged command.
config3="$work/motioncue_mpc.toml"
sed -e "s#^\(platform\|cueing\|vehicle\|servo\) = \"#\1 = \"$src/config/#" \
    -e "s|^deadline_misses_to_fault = .*|deadline_misses_to_fault = 2000|" \
    -e "s|^startup = .*|startup = \"park\"|" "$src/config/motioncue_mpc.toml" >"$config3"
grep -q '^startup = "park"' "$config3" || { echo "could not set startup in $config3"; exit 1; }
lcm-logger --lcm-url="$url" -f "$work/traffic3.lcm" >/dev/null 2>&1 &
logger3=$!
"$build/bin/motioncued" --config "$config3" --lcm-url "$url" >"$work/daemon3.log" 2>&1 &
daemon3=$!
sleep 0.5
set +e
"$python" "$src/tests/daemon/case1_client.py" --url "$url" --types "$build/generated/python" --seconds 5 \
  "${limits[@]}" --sigterm-pid "$daemon3"
client3=$?
wait "$daemon3"
daemon3_rc=$?
set -e
sleep 0.3
kill -INT "$logger3" 2>/dev/null || true
wait "$logger3" 2>/dev/null || true
cat "$work/daemon3.log"
[[ $client3 -eq 0 ]] || { echo "run 3 (MPC): the client's checks failed"; exit 1; }
[[ $daemon3_rc -eq 0 ]] || { echo "run 3 (MPC): motioncued exited with $daemon3_rc (expected 0)"; exit 1; }
"$build/bin/motioncue" replay --config "$config3" --lcm-log "$work/traffic3.lcm" --out "$work/replay3" --no-figures --quiet | tee "$work/replay3.txt"
if ! grep -q "reproduced (all within 1e-9)" "$work/replay3.txt"; then
  # The replay solves inline, on time; a plan the daemon's worker delivered late (a loaded
  # host) was discarded there and the last plan went on: then, and only then, the commands
  # may differ. The safe outcome is what is asserted: the client's checks (limits, no
  # step) passed above, and the daemon says how many of its plans were late.
  late=$(sed -n 's/^motioncued: MPC: [0-9]* solves, \([0-9]*\) late.*/\1/p' "$work/daemon3.log" | tail -1)
  if [[ -z "$late" || "$late" -eq 0 ]]; then
    echo "run 3 (MPC): the replay differs from the daemon's commands, with no late plan in the daemon (see daemon3.log)"
    exit 1
  fi
  echo "run 3 (MPC): the replay differs from the daemon's commands after $late late plans in the daemon (a loaded host); the safe outcome was checked"
fi
echo "udp integration: ok"
