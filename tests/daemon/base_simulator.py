#!/usr/bin/env python3
"""A motion base for the fault-injection tests: six legs that follow the actuator commands
they receive, and an I/O program that publishes their actual lengths (actuator_feedback_t)
at 200 Hz. It outlives the daemon: its legs keep their state when motioncued is killed and
restarted, as a real base's do. For every command it checks that the commanded length is
within v_max·dt (plus rounding) of where its legs are — a larger step would be a violent
motion on a real base — and that it is inside [length_min, length_max].

Runs until stdin closes or SIGTERM; then prints one line of JSON (commands, steps over the
limit, the largest step, out of range) and exits 0."""

import argparse
import json
import math
import signal
import socket
import struct
import sys
import threading
import time


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--group", default="239.255.76.67")
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--types", required=True)
    p.add_argument("--start-length", type=float, required=True, help="every leg's length at power-on (m)")
    p.add_argument("--velocity-max", type=float, required=True)
    p.add_argument("--length-min", type=float, required=True)
    p.add_argument("--length-max", type=float, required=True)
    p.add_argument("--dt", type=float, default=1e-3)
    p.add_argument("--actuator-channel", default="MOTIONCUE_ACTUATORS")
    p.add_argument("--feedback-channel", default="MOTIONCUE_ACTUATOR_FEEDBACK")
    a = p.parse_args()
    sys.path.insert(0, a.types)
    from motioncue.lcmtypes import actuator_command_t, actuator_feedback_t

    legs = [a.start_length] * 6
    lock = threading.Lock()
    stats = {"commands": 0, "steps_over_limit": 0, "max_step_m": 0.0, "out_of_range": 0, "first_step_m": None,
             "first_steps_m": []}
    running = [True]
    gap_start = [True]  # the next command is the first after a silence (a daemon start)

    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    rx.bind((a.group, a.port))
    rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, socket.inet_aton(a.group) + socket.inet_aton("127.0.0.1"))
    rx.settimeout(0.05)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF, socket.inet_aton("127.0.0.1"))
    want = b"LC02"
    act = a.actuator_channel.encode() + b"\0"
    limit = a.velocity_max * a.dt * (1 + 1e-9) + 1e-12

    def receive():
        last = time.monotonic()
        while running[0]:
            try:
                d = rx.recv(4096)
            except socket.timeout:
                continue
            if d[:4] != want or d[8:8 + len(act)] != act:
                continue
            now = time.monotonic()
            m = actuator_command_t.decode(d[8 + len(act):])
            with lock:
                if now - last > 0.5:
                    gap_start[0] = True
                last = now
                step = max(abs(m.length_m[i] - legs[i]) for i in range(6))
                stats["commands"] += 1
                if gap_start[0]:
                    stats["first_steps_m"].append(step)
                    gap_start[0] = False
                stats["max_step_m"] = max(stats["max_step_m"], step)
                if step > limit:
                    stats["steps_over_limit"] += 1
                for i in range(6):
                    if not (a.length_min - 1e-9 <= m.length_m[i] <= a.length_max + 1e-9) or not math.isfinite(m.length_m[i]):
                        stats["out_of_range"] += 1
                    legs[i] = m.length_m[i]  # an ideal servo: the leg is where it was commanded

    def publish():
        f = actuator_feedback_t()
        f.valid = actuator_feedback_t.LENGTH_VALID
        seq = 0
        hdr = lambda s: want + struct.pack(">I", s & 0xFFFFFFFF) + a.feedback_channel.encode() + b"\0"
        while running[0]:
            with lock:
                f.length_m = list(legs)
            f.seq = seq
            f.utime = int(time.time() * 1e6)
            tx.sendto(hdr(seq) + f.encode(), (a.group, a.port))
            seq += 1
            time.sleep(0.005)

    def stop(*_):
        running[0] = False

    signal.signal(signal.SIGTERM, stop)
    threads = [threading.Thread(target=receive, daemon=True), threading.Thread(target=publish, daemon=True)]
    for t in threads:
        t.start()
    print("base: ready", flush=True)
    try:
        while running[0]:
            if not sys.stdin.readline():
                break
    except Exception:
        pass
    running[0] = False
    for t in threads:
        t.join(timeout=1.0)
    with lock:
        print(json.dumps(stats), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
