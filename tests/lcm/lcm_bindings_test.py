#!/usr/bin/env python3
"""The installed LCM bindings, in their three languages (docs/lcm.md):

1. Python: ``motioncue.lcmtypes`` imports from the given folder; messages round-trip.
2. They are written to an LCM log (PyPI lcm's EventLog) and lcm-spy's own decoder
   (lcm.spy.LCMTypeDatabase, tests/lcm/SpyDecode.java) reads them back from the Java jar
   headlessly: every field equal to what was written.
3. The lcm-spy command of docs/lcm.md starts (headless: it gets as far as opening its window)
   and finds our five types in the jar.

    lcm_bindings_test.py PYTHON_DIR JAR LCM_JAR JAVA JAVAC WORK
"""
import math
import os
import re
import subprocess
import sys

py_dir, jar, lcm_jar, java, javac, work = sys.argv[1:7]
sys.path.insert(0, py_dir)
import lcm  # noqa: E402  (PyPI lcm, the project venv)
from motioncue.lcmtypes import actuator_command_t, platform_status_t, vehicle_state_t  # noqa: E402

failures = []


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        failures.append(what)


os.makedirs(work, exist_ok=True)
v = vehicle_state_t()
v.utime, v.session_id, v.seq, v.source_id = 1234567, -42, 7, 3
v.accel_kind = vehicle_state_t.SPECIFIC_FORCE
v.accel_mps2 = [1.5, -0.25, 0.125]
v.specific_force_mps2 = [0.5, 2.0 / 3.0, 9.80665]
v.angular_velocity_radps = [0.01, -0.02, math.pi]
v.roll_rad, v.pitch_rad, v.speed_mps = -0.1, 0.2, 27.5
v.auth_tag = [0] * 32
s = platform_status_t()
s.utime, s.state = 99, platform_status_t.ENGAGED
s.position_cmd_m = [0.1, -0.2, 0.3]
s.attitude_cmd_rad = [0.01, 0.02, -0.03]
s.software_version = list(b"0.1.0 test") + [0] * 22
c = actuator_command_t()
c.utime, c.tick = 5, 6
w = vehicle_state_t.decode(v.encode())
check(list(w.specific_force_mps2) == v.specific_force_mps2 and w.session_id == -42, "Python round trip of vehicle_state_t")

log_path = os.path.join(work, "bindings.lcmlog")
log = lcm.EventLog(log_path, "w", overwrite=True)
for ch, m in [("MOTIONCUE_VEHICLE_STATE", v), ("MOTIONCUE_STATUS", s), ("MOTIONCUE_ACTUATORS", c)]:
    log.write_event(m.utime, ch, m.encode())
log.close()

classes = os.path.join(work, "classes")
os.makedirs(classes, exist_ok=True)
here = os.path.dirname(os.path.abspath(__file__))
subprocess.run([javac, "-nowarn", "-cp", lcm_jar, "-d", classes, os.path.join(here, "SpyDecode.java")], check=True)
jchart2d = "/usr/share/java/jchart2d.jar"  # lcm-spy's charts (libjchart2d-java): its classes load without noise
out = subprocess.run([java, "-Djava.awt.headless=true", "-cp", os.pathsep.join([lcm_jar, jchart2d, jar, classes]), "SpyDecode", log_path],
                     capture_output=True, text=True, timeout=120)
print(out.stdout + out.stderr)
check(out.returncode == 0, "SpyDecode ran")
lines = {ln.split()[0]: ln for ln in out.stdout.splitlines() if ln.startswith("MOTIONCUE_")}


def fields(line):
    return dict(re.findall(r"(\w+)=(\S+)", line))


def numbers(text):
    return [float(x) for x in text.strip("[]").split(",") if x]


f = fields(lines.get("MOTIONCUE_VEHICLE_STATE", ""))
check(" motioncue.vehicle_state_t " in lines.get("MOTIONCUE_VEHICLE_STATE", ""), "lcm-spy's type database names motioncue.vehicle_state_t")
for name in ["accel_mps2", "specific_force_mps2", "angular_velocity_radps"]:
    check(name in f and numbers(f[name]) == getattr(v, name), "Java decodes vehicle_state_t.%s as written" % name)
for name in ["roll_rad", "pitch_rad", "speed_mps"]:
    check(name in f and float(f[name]) == getattr(v, name), "Java decodes vehicle_state_t.%s" % name)
check(f.get("session_id") == "-42" and f.get("accel_kind") == str(vehicle_state_t.SPECIFIC_FORCE), "Java decodes the integers")
g = fields(lines.get("MOTIONCUE_STATUS", ""))
check(g.get("software_version") == '"0.1.0test"', "Java decodes platform_status_t.software_version")
check("position_cmd_m" in g and numbers(g["position_cmd_m"]) == s.position_cmd_m, "Java decodes platform_status_t.position_cmd_m")
check(" motioncue.actuator_command_t " in lines.get("MOTIONCUE_ACTUATORS", ""), "actuator_command_t decoded")
check("UNKNOWN" not in out.stdout and "events=3" in out.stdout, "every event's fingerprint found in the jar")

# docs/lcm.md's lcm-spy command, headless: it must find our types and get as far as its window.
spy = subprocess.run([java, "-Djava.awt.headless=true", "-Djava.net.preferIPv4Stack=true", "-Xmx128m", "-cp",
                      os.pathsep.join([lcm_jar, jchart2d, jar]), "lcm.spy.Spy",
                      "--lcm-url=memq://"], capture_output=True, text=True, timeout=120)
print(spy.stdout + spy.stderr)
check("Found 5 LCM types" in spy.stdout + spy.stderr, "lcm-spy finds the 5 motioncue types in the jar")
check("HeadlessException" in spy.stderr and "JFrame" in spy.stderr, "lcm-spy starts and reaches its window (headless here)")
print("lcm bindings: " + ("all passed" if not failures else "%d failed" % len(failures)))
sys.exit(1 if failures else 0)
