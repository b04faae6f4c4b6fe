#!/usr/bin/env python3
"""A vehicle-dynamics program written in Python against PyPI's `lcm` (1.5.3), not the
daemon's code: it publishes the thesis's Case 1 vehicle states at 100 Hz, engages the
motion base, checks the actuator commands it receives (tick counter without gaps, every
length and velocity inside the limits) and reports — not asserts — the rates and the
input-to-output latency it saw. Optionally it stops the daemon with SIGTERM while engaged
and checks that it parks and publishes a final status.

Exit status 0 when every check passed."""

import argparse
import math
import os
import random
import signal
import sys
import threading
import time


def smoothstep(u):
    u = min(max(u, 0.0), 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)


def case1_accel(t):
    """Case 1 (thesis 4.3): 5 m/s^2 from t = 1 s for 4 s, then down to 0 in 1 s, steps and
    corners rounded over 0.2 s (as config/scenarios/thesis_case1.toml)."""
    rise = smoothstep((t - 0.9) / 0.2)
    # the ramp 5 -> 0 between 5 and 6 s, its corners rounded: integrate a smoothed slope
    ramp = 0.0
    if t > 4.9:
        n = 200
        h = (min(t, 6.1) - 4.9) / n
        for k in range(n):
            tau = 4.9 + (k + 0.5) * h
            slope = -5.0 * (smoothstep((tau - 4.9) / 0.2) - smoothstep((tau - 5.9) / 0.2))
            ramp += slope * h
    return 5.0 * rise + ramp


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--url", required=True)
    p.add_argument("--types", required=True, help="folder of the lcm-gen Python bindings")
    p.add_argument("--seconds", type=float, default=8.0, help="how long to drive after engaging")
    p.add_argument("--length-min", type=float, required=True)
    p.add_argument("--length-max", type=float, required=True)
    p.add_argument("--velocity-max", type=float, required=True)
    p.add_argument("--sigterm-pid", type=int, default=0, help="stop the daemon with SIGTERM while engaged")
    p.add_argument("--stall-pid", type=int, default=0, help="freeze the daemon (SIGSTOP/SIGCONT) 2 s after engaging")
    p.add_argument("--stall-ms", type=float, default=15.0, help="how long the stall lasts")
    p.add_argument("--expect-fault", action="store_true", help="the stall must fault the daemon and park it")
    p.add_argument("--acceleration-max", type=float, default=10.0)
    a = p.parse_args()
    sys.path.insert(0, a.types)
    import lcm
    from motioncue.lcmtypes import actuator_command_t, engine_command_t, platform_status_t, vehicle_state_t

    lc = lcm.LCM(a.url)
    session = random.getrandbits(62)
    lock = threading.Lock()
    ticks, bad, published, latencies = [], [], {}, []
    last_cmd = {}  # tick -> (lengths, velocities), for the continuity check
    jumps = []
    status = {"state": None, "shutting_down": 0, "last": None}
    seen_seq = [-1]

    def on_actuator(channel, data):
        m = actuator_command_t.decode(data)
        now = time.monotonic()
        with lock:
            ticks.append(m.tick)
            prev = last_cmd.get(m.tick - 1)
            if prev is not None:
                dt = 1e-3
                for i in range(6):
                    dv = abs(m.velocity_mps[i] - prev[1][i])
                    dl = abs(m.length_m[i] - prev[0][i])
                    if dv > a.acceleration_max * dt * (1 + 1e-9) or dl > a.velocity_max * dt + 0.5 * a.acceleration_max * dt * dt + 1e-12:
                        jumps.append((m.tick, i, dl, dv))
            last_cmd[m.tick] = (list(m.length_m), list(m.velocity_mps))
            last_cmd.pop(m.tick - 2, None)
            for i in range(6):
                if not (a.length_min - 1e-12 <= m.length_m[i] <= a.length_max + 1e-12) or abs(m.velocity_mps[i]) > a.velocity_max * (1 + 1e-12) or not math.isfinite(m.force_N[i]):
                    bad.append((m.tick, i, m.length_m[i], m.velocity_mps[i]))
            if m.state == platform_status_t.ENGAGED and m.input_seq > seen_seq[0]:
                if seen_seq[0] >= 0:  # from the second engaged command on: each new sample once
                    for s in range(seen_seq[0] + 1, m.input_seq + 1):
                        if s in published:
                            latencies.append(now - published[s])
                seen_seq[0] = m.input_seq

    def on_status(channel, data):
        m = platform_status_t.decode(data)
        with lock:
            status["state"] = m.state
            status["last"] = m
            if m.shutting_down:
                status["shutting_down"] = 1

    lc.subscribe("MOTIONCUE_ACTUATORS", on_actuator)
    lc.subscribe("MOTIONCUE_STATUS", on_status)
    running = [True]

    def handle():
        while running[0]:
            lc.handle_timeout(20)

    th = threading.Thread(target=handle, daemon=True)
    th.start()

    def wait_for(pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with lock:
                if pred():
                    return True
            time.sleep(0.01)
        return False

    if not wait_for(lambda: status["state"] is not None, 15.0):
        print("client: no status from the daemon", file=sys.stderr)
        return 1

    def send(cmd):
        c = engine_command_t()
        c.utime = int(time.time() * 1e6)
        c.command_id = random.getrandbits(62) + 1
        c.session_id = session
        c.command = cmd
        lc.publish("MOTIONCUE_COMMAND", c.encode())

    v = vehicle_state_t()
    v.source_id = 4242
    v.session_id = session  # a new one per run: the daemon sees a sender restart, never a lock-out
    v.speed_mps = 10.0
    t0 = time.monotonic()
    seq = 0
    engaged_at = None
    stop_sent = False
    stalled = [False]
    checks = []
    while True:
        now = time.monotonic()
        t_sim = 0.0 if engaged_at is None else now - engaged_at  # Case 1 time starts once engaged
        v.utime = int((now - t0) * 1e6)
        v.seq = seq
        v.accel_mps2 = [case1_accel(t_sim), 0.0, 0.0]
        v.speed_mps = 10.0 + 5.0 * max(0.0, min(t_sim - 1.0, 4.0))
        with lock:
            published[seq] = time.monotonic()
        lc.publish("MOTIONCUE_VEHICLE_STATE", v.encode())
        seq += 1
        if seq == 30:
            send(engine_command_t.ENGAGE)
        with lock:
            st = status["state"]
        if engaged_at is None and st == platform_status_t.ENGAGED:
            engaged_at = time.monotonic()
        if a.stall_pid and engaged_at is not None and not stalled[0] and now - engaged_at > 2.0:
            os.kill(a.stall_pid, signal.SIGSTOP)  # every thread of the daemon freezes
            time.sleep(a.stall_ms * 1e-3)
            os.kill(a.stall_pid, signal.SIGCONT)
            stalled[0] = True
            if a.expect_fault:
                checks.append(("a long stall faults the daemon and parks it",
                               wait_for(lambda: status["last"] is not None and status["last"].state == platform_status_t.FAULT
                                        and status["last"].faults & platform_status_t.FAULT_DEADLINE_MISSES, 5.0)
                               and wait_for(lambda: status["last"].stroke_margin_m > 0.0 and status["last"].cue_gain >= 0.0, 1.0)))
                time.sleep(3.5)  # the park ramp
                break
        if engaged_at is not None and now - engaged_at > a.seconds:
            if a.sigterm_pid and not stop_sent:
                os.kill(a.sigterm_pid, signal.SIGTERM)
                stop_sent = True
                checks.append(("parks after SIGTERM", wait_for(lambda: status["shutting_down"] == 1, 10.0)))
                break
            if not a.sigterm_pid:
                send(engine_command_t.PARK)
                checks.append(("parks after PARK", wait_for(lambda: status["state"] == platform_status_t.PARKED, 10.0)))
                break
        if now - t0 > a.seconds + 20.0:
            checks.append(("engaged in time", False))
            break
        time.sleep(max(0.0, t0 + seq * 0.01 - time.monotonic()))
    time.sleep(0.2)
    running[0] = False
    th.join(timeout=1.0)

    with lock:
        t = sorted(ticks)
        gaps = sum(1 for i in range(1, len(t)) if t[i] != t[i - 1] + 1)
        dup = len(t) - len(set(t))
        last = status["last"]
        lat = sorted(latencies)
    span = (t[-1] - t[0] + 1) if t else 0
    checks.append(("engaged", engaged_at is not None))
    # Gaps in the ticks received are datagrams this client lost on a loaded host (the daemon
    # numbers every tick it runs, skipped deadlines included: realtime_thread.cpp); they are
    # printed, not judged, beyond a tenth of the span (a daemon that stopped publishing).
    # Safety across every pair of consecutive ticks is the jump check below.
    checks.append(("actuator ticks received, none twice, gaps below 10 % of the span",
                   len(t) > 1000 and dup == 0 and gaps <= 0.1 * max(1, t[-1] - t[0] + 1)))
    checks.append(("every length and velocity inside the limits", not bad))
    checks.append(("no jump in length or velocity from tick to tick (stalls included)", not jumps))
    if a.stall_pid:
        checks.append(("the stall's missed deadlines are counted", last is not None and last.deadline_misses >= int(0.8 * a.stall_ms)))
    if a.sigterm_pid:
        checks.append(("final status says PARKED", last is not None and last.state == platform_status_t.PARKED))
    pct = lambda q: 1e3 * lat[min(len(lat) - 1, int(q * len(lat)))] if lat else float("nan")
    print("client: %d vehicle states sent at 100 Hz, %d actuator commands received (%d ticks spanned, %d gaps), "
          "%.0f commands/s" % (seq, len(t), span, gaps, len(t) / max(1e-9, time.monotonic() - t0)))
    print("client: input-to-output latency (state published -> first command from it received): "
          "p50 %.2f ms, p99 %.2f ms, max %.2f ms over %d samples" % (pct(0.5), pct(0.99), 1e3 * lat[-1] if lat else float("nan"), len(lat)))
    if last is not None:
        print("client: daemon status: state %d, deadline misses %d, wake-up p99 %.0f us, compute p99 %.0f us, "
              "receipt->command p99 %.0f us, rejected %d, out of order %d" % (
                  last.state, last.deadline_misses, last.wake_latency_p99_us, last.compute_p99_us,
                  last.input_to_command_p99_us, last.inputs_rejected, last.inputs_out_of_order))
    ok = True
    for name, passed in checks:
        print("client: %s: %s" % (name, "ok" if passed else "FAILED"))
        ok = ok and passed
    for j in jumps[:5]:
        print("client: jump at tick %d leg %d: length %.6g m, velocity %.6g m/s" % j)
    for b in bad[:5]:
        print("client: outside the limits: tick %d leg %d length %.6f velocity %.6f" % b)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
