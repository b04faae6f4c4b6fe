#!/usr/bin/env python3
"""Replays engine configurations on drives and prints the perception and workspace tables of
docs/evaluation.md (markdown) from the summary.json files, so that every number there can be
re-measured with one command:

    scripts/evaluate.py                                   # the three shipped tunings, plant on (CVODE)
    scripts/evaluate.py --plant off --config config/motioncue.toml --config config/motioncue_aggressive.toml
    scripts/evaluate.py --scenario config/scenarios/mixed_drive.toml --out report/eval
    scripts/evaluate.py --omct                            # the tunings' OMCT table (cueing chain, --short)

Options are passed to `motioncue replay` (--plant, --jobs); the report folders stay in --out
(default: a temporary folder, removed). Exit status: that of the replay.
"""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent.parent
SHIPPED_CONFIGS = ["config/motioncue_conservative.toml", "config/motioncue.toml", "config/motioncue_aggressive.toml"]
SHIPPED_DRIVES = ["config/scenarios/thesis_case1.toml", "config/scenarios/thesis_case2.toml",
                  "config/scenarios/double_lane_change.toml", "config/scenarios/hard_brake.toml"]
DEG = 180.0 / 3.141592653589793


def label(config):
    stem = pathlib.Path(config).stem
    return {"motioncue": "default"}.get(stem, stem.replace("motioncue_", ""))


def report_folder(out, configs, config, drive, n_drives):
    """Where `motioncue replay` puts the report of (config, drive) (docs/engine.md)."""
    d = pathlib.Path(out)
    if len(configs) > 1:
        stems = [pathlib.Path(c).stem for c in configs]
        stem = pathlib.Path(config).stem
        name = stem if stems.count(stem) == 1 else pathlib.Path(config).parent.name + "_" + stem
        d = d / name
    if n_drives > 1:
        d = d / pathlib.Path(drive).stem
    return d


def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}f}"


def wrap(deg):
    return (deg + 180.0) % 360.0 - 180.0


def omct_table(a, configs, out):
    """Gain ∠ phase at 0.1, 1, 3.98 and 15.85 rad/s per test and configuration (cueing chain)."""
    import csv
    tables = {}
    for c in configs:
        d = pathlib.Path(out) / ("omct_" + pathlib.Path(c).stem)
        cmd = [a.motioncue, "omct", "--short", "--plant", "off", "--config", c, "--out", str(d), "--no-figures", "--quiet"]
        print("$ " + " ".join(cmd), file=sys.stderr)
        rc = subprocess.call(cmd)
        if rc != 0:
            return rc
        with open(d / "omct.csv") as f:
            tables[c] = [r for r in csv.DictReader(f) if r["chain"] == "cueing"]
    tests = list(dict.fromkeys(r["test"] for r in tables[configs[0]]))
    print("| test | " + " | ".join(label(c) for c in configs) + " |")
    print("|---|" + "---|" * len(configs))
    for t in tests:
        cells = []
        for c in configs:
            rows = [r for r in tables[c] if r["test"] == t]
            pts = [rows[k] for k in (0, 5, 8, 11)]
            cells.append(" · ".join(f"{float(r['gain']):.3g} ∠{wrap(float(r['phase_deg'])):.0f}°" for r in pts))
        print(f"| {t} | " + " | ".join(cells) + " |")
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--config", action="append", help="engine configuration (repeatable; default: the three shipped)")
    p.add_argument("--scenario", action="append", help="scenario (repeatable; default: the four shipped)")
    p.add_argument("--plant", choices=["on", "off"], help="override the configurations' plant")
    p.add_argument("--jobs", type=int, help="parallel engines")
    p.add_argument("--out", help="keep the reports here (default: a temporary folder)")
    p.add_argument("--motioncue", default=str(HERE / "build/bin/motioncue"), help="the motioncue tool")
    p.add_argument("--omct", action="store_true", help="the OMCT table of the configurations instead (cueing chain, --short)")
    a = p.parse_args()
    configs = a.config or [str(HERE / c) for c in SHIPPED_CONFIGS]
    drives = a.scenario or [str(HERE / s) for s in SHIPPED_DRIVES]
    out = a.out or tempfile.mkdtemp(prefix="motioncue-evaluate-")
    if a.omct:
        rc = omct_table(a, configs, out)
        if not a.out:
            shutil.rmtree(out, ignore_errors=True)
        return rc
    cmd = [a.motioncue, "replay", "--out", out, "--no-figures", "--quiet"]
    for c in configs:
        cmd += ["--config", c]
    for s in drives:
        cmd += ["--scenario", s]
    if a.plant:
        cmd += ["--plant", a.plant]
    if a.jobs:
        cmd += ["--jobs", str(a.jobs)]
    print("$ " + " ".join(cmd), file=sys.stderr)
    rc = subprocess.call(cmd)
    if rc != 0:
        return rc
    runs = {}
    for c in configs:
        for s in drives:
            f = report_folder(out, configs, c, s, len(drives)) / "summary.json"
            runs[(c, s)] = json.loads(f.read_text())
    names = {s: pathlib.Path(s).stem for s in drives}

    def index(c, s):
        return runs[(c, s)]["perception"]["error_index"]

    print("| tuning | mean error index | " + " | ".join(names[s] for s in drives) + " |")
    print("|---|---|" + "---|" * len(drives))
    for c in configs:
        mean = sum(index(c, s) for s in drives) / len(drives)
        print(f"| {label(c)} | **{mean:.2f}** | " + " | ".join(f"{index(c, s):.2f}" for s in drives) + " |")
    print()
    print("| scenario | tuning | error index | RMS error f_x, f_y, f_z (m/s²) | RMS error ω_x, ω_y, ω_z (°/s) "
          "| peak error f_x (m/s²), ω_y (°/s) | correlation f_x, f_y | above threshold f_x, f_y (s) "
          "| false cues, all axes (count / s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for s in drives:
        for i, c in enumerate(configs):
            ax = runs[(c, s)]["perception"]["axes"]
            f = [ax[k]["rms_error_mps2"] for k in ("f_x", "f_y", "f_z")]
            w = [ax[k]["rms_error_radps"] * DEG for k in ("w_x", "w_y", "w_z")]
            fc = sum(ax[k]["false_cues"] for k in ax)
            fs = sum(ax[k]["false_cue_s"] for k in ax)
            print(f"| {names[s] if i == 0 else ''} | {label(c)} | **{index(c, s):.2f}** | "
                  f"{f[0]:.2f}, {f[1]:.2f}, {f[2]:.3f} | {w[0]:.2f}, {w[1]:.2f}, {w[2]:.2f} | "
                  f"{ax['f_x']['peak_error_mps2']:.2f}, {ax['w_y']['peak_error_radps'] * DEG:.1f} | "
                  f"{fmt(ax['f_x']['correlation'])}, {fmt(ax['f_y']['correlation'])} | "
                  f"{ax['f_x']['above_threshold_s']:.1f}, {ax['f_y']['above_threshold_s']:.1f} | {fc} / {fs:.1f} |")
    print()
    print("| scenario | tuning | peak stroke use, legs 1–6 | max | min stroke margin (mm) | guard active (s) "
          "| commanded from the guard's legs (ticks) | max leg force (N) |")
    print("|---|---|---|---|---|---|---|---|")
    for s in drives:
        for i, c in enumerate(configs):
            r = runs[(c, s)]
            use = r["peak_stroke_use_per_leg"]
            print(f"| {names[s] if i == 0 else ''} | {label(c)} | {' '.join(f'{u:.2f}' for u in use)} | "
                  f"**{max(use):.2f}** | {r['min_stroke_margin_m'] * 1e3:.1f} | {r['guard_active_s']:.3g} | "
                  f"{r.get('command_from_legs_ticks', '–')} | {r['max_leg_force_N']:.0f} |")
    if not a.out:
        shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
