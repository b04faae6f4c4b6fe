#!/usr/bin/env python3
"""The three bridge commands as a user runs them: --dry-run output (the worked examples of
docs/integrations.md, computed here independently), malformed packets counted, exit codes
(2 for bad input), SIGTERM and --max-packets ending a run with exit 0 and a summary.
Packets are built with struct from the public descriptions (little-endian).
    bridge_cli.py BUILD_DIR SOURCE_DIR"""
import math
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import time

build, src = sys.argv[1], sys.argv[2]
bin_ = os.path.join(build, "bin")
failures = []
passes = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    (passes if cond else failures).append(what)


def samples(text):
    """The f_V, w_V, roll, pitch of every dry-run line."""
    out = []
    for line in text.splitlines():
        m = re.search(r"f_V \[m/s\^2\] (\S+) (\S+) (\S+)  w_V \[rad/s\] (\S+) (\S+) (\S+)  roll (\S+) rad  pitch (\S+) rad", line)
        if m:
            out.append([float(x) for x in m.groups()])
    return out


def close(a, b, tol=2e-4):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def send(port, packets):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for p in packets:
        s.sendto(p, ("127.0.0.1", port))
        time.sleep(0.01)
    s.close()


class Bridge:
    """A bridge process; returns once it says it is listening (its socket is bound then)."""

    def __init__(self, cmd):
        self.p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.first = self.p.stderr.readline()  # "...: listening on UDP 127.0.0.1:PORT, ..."

    def send_signal(self, sig):
        self.p.send_signal(sig)

    def communicate(self, timeout):
        out, err = self.p.communicate(timeout=timeout)
        return out, self.first + err

    @property
    def returncode(self):
        return self.p.returncode


def start(cmd):
    return Bridge(cmd)


config = os.path.join(src, "config")

# ---- generic, stdin: the IMU logger's worked example ------------------------------------
g0 = 9.80665
lines = "time_ms,acc_x_g,acc_y_g,acc_z_g,gyro_x_dps,gyro_y_dps,gyro_z_dps\n1500,-0.50,-0.30,-1.00,0.0,0.0,-20.0\n1501,-0.5,oops,-1,0,0,0\n"
r = subprocess.run([os.path.join(bin_, "motioncue-bridge-generic"), "--mapping", os.path.join(config, "bridges", "imu_logger_csv.toml"),
                    "--stdin", "--dry-run"], input=lines, capture_output=True, text=True, timeout=30)
s = samples(r.stdout)
check(r.returncode == 0, "generic --stdin --dry-run exits 0 at the end of input")
check(len(s) == 1 and close(s[0][:6], [-0.5 * g0, 0.3 * g0, g0, 0, 0, 20 * math.pi / 180]),
      "generic: the IMU line converted (g -> m/s^2, y and z negated, deg/s -> rad/s): %s" % s)
check("utime 1500000 us (source)" in r.stdout, "generic: the source's time stamp carried (1500 ms)")
check("field acc_y_g is missing or not a number" in r.stderr and "1 dropped" in r.stderr and "parse 1" in r.stderr,
      "generic: the bad line dropped, counted, the column named")

# ---- generic: a bad mapping is exit 2 naming file and line ------------------------------
bad = os.path.join(build, "bridge_cli_bad_mapping.toml")
with open(bad, "w") as f:
    f.write('[source]\nformat = "csv"\ngravity_included = true\n[[field]]\nquantity = "accel"\naxis = "x"\ncolumn = 1\nunit = "deg"\n')
r = subprocess.run([os.path.join(bin_, "motioncue-bridge-generic"), "--mapping", bad, "--stdin", "--dry-run"], input="",
                   capture_output=True, text=True, timeout=30)
check(r.returncode == 2 and "bridge_cli_bad_mapping.toml:8" in r.stderr and '"deg"' in r.stderr,
      "generic: a wrong unit is exit 2 with file:line, key and value: " + r.stderr.strip())

# ---- LFS: OutSimPack over UDP, the worked example, a truncated packet, SIGTERM ----------
def outsim(time_ms, angvel, heading, pitch, roll, accel, vel, pos=(0, 0, 0)):
    return struct.pack("<I3f3f3f3f3i", time_ms, *angvel, heading, pitch, roll, *accel, *vel, *[int(p * 65536) for p in pos])


H = 0.6
fwd = (-math.sin(H), math.cos(H))
pkt = outsim(1000, (0, 0, 0.2), H, 0.03, 0.05, (-4 * fwd[0], -4 * fwd[1], 0), (20 * fwd[0], 20 * fwd[1], 0))
check(len(pkt) == 64, "the OutSimPack written by struct is 64 bytes")
port = free_port()
p = start([os.path.join(bin_, "motioncue-bridge-lfs"), "--port", str(port), "--dry-run"])
send(port, [pkt] * 5 + [pkt[:40], pkt + b"\0" * 8])
time.sleep(0.3)
p.send_signal(signal.SIGTERM)
out, err = p.communicate(timeout=10)
s = samples(out)
check(p.returncode == 0, "lfs: SIGTERM ends the run with exit 0 (got %s)" % p.returncode)
check(len(s) == 5 and close(s[0], [-3.7039, 0.4961, 9.9132, 0.0060, 0.0100, 0.1997, 0.05, -0.03], 2e-3),
      "lfs: the worked example (heading 0.6, pitch 0.03, roll 0.05, braking 4 m/s^2): %s" % (s[:1],))
check("stopped: 7 received, 5 published, 2 dropped (truncated 1, oversized 1" in err, "lfs: the summary counts them: " + err.strip().splitlines()[-1])
check("dropped a truncated packet: 40 bytes" in err, "lfs: the truncated packet's message says its size")

# ---- LFS: OutSimPack2 with --outsim-opts ff (272 bytes) and the ID variant -------------
main = pkt[4:64]
pack2 = b"LFST" + struct.pack("<iI", 3, 2000) + main + b"\0" * (272 - 72)
check(len(pack2) == 272, "OutSimPack2 for Opts ff is 272 bytes")
port = free_port()
p = start([os.path.join(bin_, "motioncue-bridge-lfs"), "--port", str(port), "--dry-run", "--outsim-opts", "ff", "--max-packets", "2"])
send(port, [pack2, b"XFST" + pack2[4:]])
out, err = p.communicate(timeout=10)
s = samples(out)
check(p.returncode == 0 and len(s) == 1 and close(s[0][:3], [-3.7039, 0.4961, 9.9132], 2e-3),
      "lfs: OutSimPack2 ff converted the same; --max-packets ends the run")
check("bad_magic 1" in err and "field header" in err, "lfs: a wrong 'LFST' header is counted and named")
r = subprocess.run([os.path.join(bin_, "motioncue-bridge-lfs"), "--outsim-opts", "4", "--dry-run"], capture_output=True, text=True, timeout=10)
check(r.returncode == 2 and "OSO_MAIN" in r.stderr, "lfs: Opts without OSO_MAIN is exit 2: " + r.stderr.strip())

# ---- BeamNG: the worked example --------------------------------------------------------
def beamng(acc, roll, pitch, yawrate=0.0):
    return b"BNG1" + struct.pack("<21f", 1, 2, 3, 0, -20, 0, *acc, 0, 0, 1, roll, pitch, 0, 0, 0, yawrate, 0, 0, 0)


b = beamng((2.0, 3.0, 0.5), 0.04, -0.02, 0.1)
check(len(b) == 88, "the MotionSim packet written by struct is 88 bytes")
port = free_port()
p = start([os.path.join(bin_, "motioncue-bridge-beamng"), "--port", str(port), "--dry-run", "--max-packets", "3"])
nan = bytearray(b)
nan[36:40] = struct.pack("<f", float("nan"))
send(port, [b, bytes(nan), b[:80]])
out, err = p.communicate(timeout=10)
s = samples(out)
check(p.returncode == 0 and len(s) == 1 and close(s[0][:3], [-3.1962, 2.3922, 10.3002], 2e-3) and close(s[0][5:8], [0.1, 0.04, 0.02], 2e-5),
      "beamng: the worked example (braking 3, left 2, up 0.5, rolled 0.04, nose down 0.02): %s" % s)
check("field accZ is nan" in err and "non_finite 1" in err and "truncated 1" in err, "beamng: NaN named, truncated counted")
r = subprocess.run([os.path.join(bin_, "motioncue-bridge-beamng"), "--roll-sign", "2"], capture_output=True, text=True, timeout=10)
check(r.returncode == 2, "beamng: --roll-sign 2 is exit 2")

# Two bridges cannot share a port: the second says so and exits 1.
port = free_port()
p = start([os.path.join(bin_, "motioncue-bridge-beamng"), "--port", str(port), "--dry-run"])
r = subprocess.run([os.path.join(bin_, "motioncue-bridge-lfs"), "--port", str(port), "--dry-run"], capture_output=True, text=True, timeout=10)
p.send_signal(signal.SIGINT)
p.communicate(timeout=10)
check(r.returncode == 1 and "cannot bind" in r.stderr, "a port in use: exit 1 with the reason: " + r.stderr.strip())
check(p.returncode == 0, "SIGINT ends a bridge with exit 0")

print("%d passed, %d failed" % (len(passes), len(failures)))
sys.exit(1 if failures else 0)
