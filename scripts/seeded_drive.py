#!/usr/bin/env python3
"""A seeded random drive as a recorded-drive CSV (the replay's --input), for benchmarks of
long runs: city and country driving in segments of 4-40 s (accelerate, cruise, brake, curves,
lane changes), each input a smooth (raised-cosine) ramp between segment levels, written in
chunks (memory independent of the duration).

    scripts/seeded_drive.py --seed 1 --duration-s 3600 --out /tmp/drive_1h.csv

Columns: time_s, ax_mps2, ay_mps2, az_mps2 (CG, vehicle axes, gravity excluded), wx_radps,
wy_radps, wz_radps, speed_mps; sampled at --rate-hz (default 100 Hz).
"""

import argparse
import sys

import numpy as np


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--duration-s", type=float, required=True)
    p.add_argument("--rate-hz", type=float, default=100.0)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    if not (a.duration_s > 0 and a.rate_hz > 0):
        print("seeded_drive.py: --duration-s and --rate-hz must be > 0", file=sys.stderr)
        return 2
    rng = np.random.default_rng(a.seed)
    dt = 1.0 / a.rate_hz
    n = int(round(a.duration_s * a.rate_hz)) + 1
    # Segment levels: forward acceleration (m/s²) and yaw rate (rad/s).
    speed, ax0, r0, t_seg = 15.0, 0.0, 0.0, 0.0
    with open(a.out, "w") as f:
        f.write("time_s,ax_mps2,ay_mps2,az_mps2,wx_radps,wy_radps,wz_radps,speed_mps\n")
        i = 0
        while i < n:
            length = rng.uniform(4.0, 40.0)
            kind = rng.choice(["cruise", "accelerate", "brake", "curve", "lane"], p=[0.3, 0.2, 0.2, 0.2, 0.1])
            ax1 = {"cruise": 0.0, "accelerate": rng.uniform(0.5, 3.0), "brake": -rng.uniform(0.5, 6.0)}.get(kind, 0.0)
            r1 = rng.uniform(-0.3, 0.3) if kind == "curve" else 0.0
            m = min(n - i, max(2, int(length * a.rate_hz)))
            t = (np.arange(m) + i) * dt
            u = np.arange(m) / m
            ramp = 0.5 - 0.5 * np.cos(np.pi * np.minimum(1.0, u * length / min(2.0, length)))
            ax = ax0 + (ax1 - ax0) * ramp
            r = r0 + (r1 - r0) * ramp
            if kind == "lane":  # one sine period of yaw rate: a lane change
                r = r + 0.08 * np.sin(2 * np.pi * u)
            v = np.maximum(0.0, speed + np.cumsum(ax) * dt)
            ax = np.where(v <= 0.0, 0.0, ax)
            ay = v * r
            wy = -0.004 * np.gradient(ax, dt)  # a little body pitch with the braking
            wx = 0.004 * np.gradient(ay, dt)
            block = np.column_stack([t, ax, ay, np.zeros(m), wx, wy, r, v])
            np.savetxt(f, block, fmt="%.6f", delimiter=",")
            speed, ax0, r0 = float(v[-1]), float(ax[-1]), float(r[-1])
            i += m
    return 0


if __name__ == "__main__":
    sys.exit(main())
