#!/usr/bin/env python3
"""The systemd unit (config/systemd/motioncued.service.in, as configured by CMake):

- `systemd-analyze security --offline=true --threshold=20`: overall exposure <= 2.0 (the tool
  scores 0-100 internally, 10x the printed figure); skipped with a message if systemd-analyze
  is missing or too old for --offline (systemd < 250), the directives below are checked anyway;
- a dedicated user, only CAP_SYS_NICE (SCHED_FIFO) and CAP_IPC_LOCK (mlockall) as bounding
  and ambient capabilities, RestrictRealtime not set to yes;
- Type=notify, NotifyAccess=main, WatchdogSec > 0;
- TimeoutStopSec longer than the shipped park: [daemon] park_time_s plus input_fade_time_s
  (a stop during an input loss fades, then parks);
- ExecStart names motioncued by an absolute path and the config it is given.

    test_systemd_unit.py UNIT MOTIONCUE_TOML [SYSTEMD_ANALYZE]
"""
import re
import subprocess
import sys
import tomllib

unit_path, toml_path = sys.argv[1], sys.argv[2]
analyze = sys.argv[3] if len(sys.argv) > 3 else ""
failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures.append(what)


directives = {}
for line in open(unit_path):
    line = line.strip()
    if line and not line.startswith(("#", ";", "[")) and "=" in line:
        k, v = line.split("=", 1)
        directives.setdefault(k, []).append(v)


def one(key):
    v = directives.get(key, [])
    return v[-1] if v else None


def seconds(text):
    m = re.fullmatch(r"(\d+(?:\.\d+)?)\s*(s|sec|min|ms)?", text or "")
    if not m:
        return None
    return float(m.group(1)) * {"s": 1, "sec": 1, None: 1, "min": 60, "ms": 1e-3}[m.group(2)]


# A dedicated user, the two capabilities.
check(one("User") == "motioncue" and one("Group") == "motioncue", "runs as the dedicated user motioncue")
check(one("DynamicUser") in (None, "no"), "not a dynamic user (the key file is owned by motioncue)")
caps = lambda k: set(" ".join(directives.get(k, [])).split())
check(caps("CapabilityBoundingSet") == {"CAP_SYS_NICE", "CAP_IPC_LOCK"}, "bounding set: CAP_SYS_NICE CAP_IPC_LOCK only")
check(caps("AmbientCapabilities") <= {"CAP_SYS_NICE", "CAP_IPC_LOCK"}, "ambient: at most CAP_SYS_NICE CAP_IPC_LOCK")
check(one("RestrictRealtime") in (None, "no"), "SCHED_FIFO not forbidden (RestrictRealtime)")
check(one("NoNewPrivileges") == "yes", "NoNewPrivileges=yes")
check(one("LimitRTPRIO") == "99" and one("LimitMEMLOCK") == "infinity", "RLIMIT_RTPRIO and RLIMIT_MEMLOCK allow the loop's setup")
# Notify and the watchdog.
check(one("Type") == "notify", "Type=notify")
check(one("NotifyAccess") == "main", "NotifyAccess=main")
wd = seconds(one("WatchdogSec"))
check(wd is not None and wd > 0, "WatchdogSec set (%s)" % one("WatchdogSec"))
# The stop allows the park.
with open(toml_path, "rb") as f:
    daemon = tomllib.load(f)["daemon"]
park = daemon["park_time_s"] + daemon.get("input_fade_time_s", 0.0)
stop = seconds(one("TimeoutStopSec"))
check(stop is not None and stop > park, "TimeoutStopSec %s > park_time_s + input_fade_time_s = %.1f s" % (one("TimeoutStopSec"), park))
check(one("KillSignal") == "SIGTERM", "stopped by SIGTERM (it parks)")
exec_start = one("ExecStart") or ""
check(re.match(r"/\S+/motioncued --config /\S+\.toml", exec_start) is not None, "ExecStart: absolute motioncued and --config")
check("@" not in exec_start, "ExecStart configured by CMake (no @VAR@ left)")

# systemd's own score.
if not analyze:
    print("SKIPPED: systemd-analyze not found; the directives above were checked, the exposure was not")
else:
    r = subprocess.run([analyze, "security", "--offline=true", "--threshold=20", "--no-pager", unit_path],
                       capture_output=True, text=True)
    text = r.stdout + r.stderr
    m = re.search(r"Overall exposure level for \S+: (\d+\.\d+)", text)
    if m is None and ("--offline" in text or "unrecognized option" in text):
        print("SKIPPED: this systemd-analyze has no --offline (systemd < 250); the directives above were checked")
    else:
        print("\n".join(l for l in text.splitlines() if "✗" in l or "Overall" in l))
        check(m is not None and float(m.group(1)) <= 2.0 and r.returncode == 0,
              "systemd-analyze security exposure %s <= 2.0" % (m.group(1) if m else "?"))
print("systemd unit: " + ("all passed" if not failures else "%d failed" % len(failures)))
sys.exit(1 if failures else 0)
