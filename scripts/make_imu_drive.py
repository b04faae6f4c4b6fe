#!/usr/bin/env python3
"""Writes the seeded IMU-like city drive config/drives/imu_city.csv and its clean version
config/drives/imu_city_clean.csv (docs/cueing.md, Input conditioning).

The drive (180 s, vehicle axes at the CG: x forward, y left, z up, SI): it starts mid-motion
(5 m/s, accelerating at 1.5 m/s²), cruises at up to 15 m/s, brakes hard (-4 m/s²) to a stop,
stops twice more, and turns 90° left and 90° right at 6 m/s in 7 s (peak yaw rate 0.45 rad/s,
lateral acceleration 2.7 m/s²). The vehicle stays level (no roll or pitch): its specific force is
f = (a_x, a_y, a_z + g) = (v', v·r, g).

imu_city.csv is what a phone- or dashcam-grade IMU logger records: the specific force (gravity
included) and the angular rate at irregular time stamps (intervals 8-14 ms, one in ten up to
100 ms), with road vibration (5-30 Hz, 0.5 m/s² RMS on z, 0.25 on x and y, 0.02 rad/s on the
rates) and ten isolated one-sample spikes of 8-15 m/s². imu_city_clean.csv is the same motion
at 100 Hz without vibration or spikes.

Usage: scripts/make_imu_drive.py [--seed N] [--out-dir config/drives]
Deterministic for a seed (Python's random, math only: no NumPy needed).
"""
import argparse
import math
import pathlib
import random

G = 9.81
DURATION = 180.0


def smoothstep(u):
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


# Longitudinal acceleration (m/s²) as (start_s, level, speed change): each segment's level
# blended in and out over BLEND s (a real change is never a step); its length follows from the
# speed change. Speeds follow by integration.
BLEND = 0.6
SEGMENTS = [
    (0.0, 1.5, 8.55),      # the recording starts mid-motion: 5 m/s, accelerating -> 13.55 m/s
    (20.0, -4.0, -13.55),  # hard braking -> stop
    (30.0, 1.5, 6.0),      # away -> 6 m/s
    # 40-47 s: left turn at 6 m/s
    (50.0, 1.5, 9.0),      # -> 15 m/s
    (70.0, -1.5, -9.0),    # -> 6 m/s
    # 80-87 s: right turn at 6 m/s
    (90.0, -1.5, -6.0),    # -> stop at a light
    (104.0, 1.5, 15.0),    # -> 15 m/s
    (140.0, -3.0, -15.0),  # braking -> stop
    (155.0, 1.25, 5.0),    # away again -> 5 m/s at the end
]
# (start, end, level); the first is under way at t = 0 (only its blend-out counts).
ACCEL = [(t0, t0 + dv / level + (BLEND / 2 if t0 == 0.0 else BLEND), level) for t0, level, dv in SEGMENTS]
TURNS = [(40.0, 47.0, +1), (80.0, 87.0, -1)]  # (start, end, +1 left / -1 right)
V0 = 5.0


def accel_x(t):
    a = 0.0
    for t0, t1, level in ACCEL:
        if t0 == 0.0:  # already accelerating at the first sample
            a += level * (1.0 - smoothstep((t - (t1 - BLEND)) / BLEND)) * (t <= t1)
        elif t0 - 1e-9 <= t <= t1:
            a += level * smoothstep((t - t0) / BLEND) * (1.0 - smoothstep((t - (t1 - BLEND)) / BLEND))
    return a


def yaw_rate(t, v):
    # A 90° turn: the yaw rate's smooth pulse whose integral is π/2 over the turn.
    for t0, t1, side in TURNS:
        if t0 <= t <= t1:
            T = t1 - t0
            shape = math.sin(math.pi * (t - t0) / T) ** 2  # integral T/2
            return side * (math.pi / 2.0) * shape / (T / 2.0)
    return 0.0


def truth(step=0.001):
    """The true motion on a fine grid: time, speed, a_x, yaw rate (for interpolation)."""
    ts, vs, axs, rs = [], [], [], []
    v = V0
    n = int(round(DURATION / step))
    for i in range(n + 1):
        t = i * step
        a = accel_x(t)
        if v <= 0.0 and a < 0.0:  # stopped: the brakes hold, no more deceleration
            a = 0.0
        ts.append(t)
        vs.append(v)
        axs.append(a)
        rs.append(yaw_rate(t, v))
        v = max(0.0, v + a * step)
    return ts, vs, axs, rs


class Vibration:
    """Band noise: a sum of sinusoids in [5, 30] Hz scaled to an RMS."""

    def __init__(self, rng, rms, n=24):
        self.parts = [(rng.uniform(5.0, 30.0), rng.uniform(0.0, 2.0 * math.pi)) for _ in range(n)]
        self.amp = rms * math.sqrt(2.0 / n)

    def __call__(self, t):
        return self.amp * sum(math.sin(2.0 * math.pi * f * t + p) for f, p in self.parts)


def sample(ts, vs, axs, rs, t):
    i = min(int(t / (ts[1] - ts[0])), len(ts) - 2)
    u = (t - ts[i]) / (ts[1] - ts[0])
    lerp = lambda s: s[i] + u * (s[i + 1] - s[i])
    v, ax, r = lerp(vs), lerp(axs), lerp(rs)
    return v, ax, v * r, r


def write(path, rows, header):
    with open(path, "w", encoding="ascii", newline="\n") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(f"{x:.6f}" if j == 0 else f"{x:.5f}" for j, x in enumerate(row)) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=2004)
    ap.add_argument("--out-dir", default=str(pathlib.Path(__file__).resolve().parent.parent / "config" / "drives"))
    args = ap.parse_args()
    rng = random.Random(args.seed)
    out = pathlib.Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ts, vs, axs, rs = truth()
    header = ["time_s", "fx_mps2", "fy_mps2", "fz_mps2", "wx_radps", "wy_radps", "wz_radps", "speed_mps"]

    # Clean: 100 Hz, the motion only.
    clean = []
    for i in range(int(DURATION * 100) + 1):
        t = i * 0.01
        v, ax, ay, r = sample(ts, vs, axs, rs, t)
        clean.append([t, ax, ay, G, 0.0, 0.0, r, v])
    write(out / "imu_city_clean.csv", clean, header)

    # Noisy: jittered time stamps, vibration, spikes.
    vib = [Vibration(rng, 0.25), Vibration(rng, 0.25), Vibration(rng, 0.5)]
    gyro = [Vibration(rng, 0.02), Vibration(rng, 0.02), Vibration(rng, 0.02)]
    times = [0.0]
    while True:
        dt = rng.uniform(0.008, 0.014) if rng.random() < 0.9 else rng.uniform(0.014, 0.100)
        if times[-1] + dt > DURATION:
            break
        times.append(times[-1] + dt)
    spikes = {}
    for k in rng.sample(range(50, len(times) - 50), 10):
        axis = rng.choice([0, 1, 2, 2])
        spikes[k] = (axis, rng.choice([-1.0, 1.0]) * rng.uniform(8.0, 15.0))
    noisy = []
    for k, t in enumerate(times):
        v, ax, ay, r = sample(ts, vs, axs, rs, t)
        f = [ax + vib[0](t), ay + vib[1](t), G + vib[2](t)]
        if k in spikes:
            axis, size = spikes[k]
            f[axis] += size
        w = [gyro[0](t), gyro[1](t), r + gyro[2](t)]
        noisy.append([t, *f, *w, v])
    write(out / "imu_city.csv", noisy, header)
    print(f"wrote {out / 'imu_city.csv'} ({len(noisy)} samples, {len(spikes)} spikes) and "
          f"{out / 'imu_city_clean.csv'} ({len(clean)} samples)")


if __name__ == "__main__":
    main()
