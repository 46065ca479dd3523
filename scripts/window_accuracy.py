#!/usr/bin/env python3
"""The fe model's moving window against the whole line: each case simulated twice with the built
binary, once with its run.moving_window_s (as the scene gives it, or the one given here) and once
with 0 (the whole line), and every statistic of metrics.json compared. Prints a Markdown table
(docs/lines.md keeps the one measured last) and exits 1 if a statistic moved by more than 1 %.

    scripts/window_accuracy.py [build/wirewave] [--window-s T]
    scripts/window_accuracy.py --scene FILE [--set KEY=VALUE]... [--window-s T]   (one scene of yours;
                                                                                 T 7 s unless given)

A statistic's relative change is |window - whole| / |whole|; one whose whole-line value is 0 (no
contact loss, no arcing) is compared absolutely, and shown as "0 / 0" when both are 0."""
import json
import pathlib
import subprocess
import sys
import tempfile

root = pathlib.Path(__file__).resolve().parent.parent
args = sys.argv[1:]
window, scene_file, sets = [], None, []
while "--window-s" in args or "--scene" in args or "--set" in args:
    for flag in ("--window-s", "--scene", "--set"):
        if flag in args:
            i = args.index(flag)
            value = args[i + 1]
            del args[i:i + 2]
            if flag == "--window-s":
                window = [f"run.moving_window_s={value}"]
            elif flag == "--scene":
                scene_file = pathlib.Path(value).resolve()
            else:
                sets.append(value)
exe = pathlib.Path(args[0] if args else root / "build" / "wirewave")
if sets and not scene_file:
    sys.exit("window_accuracy.py: --set goes with --scene")
if scene_file and not window:
    window = ["run.moving_window_s=7"]  # (a scene without a window of its own would compare the whole line twice)
# (label, scene, extra --set overrides)
CASES = [
    ("three_sections_300", "three_sections_300", []),
    ("three_sections_300_double", "three_sections_300_double", []),
    ("stitched_three_sections_350", "stitched_three_sections_350", []),
    ("three_sections_300 at 250 km/h", "three_sections_300", ["run.speed_kmh=250"]),
    ("three_sections_300, rise 0.05 m", "three_sections_300", ["catenary.overlaps.raise_m=0.05"]),
    ("three_sections_300, rise 0.2 m", "three_sections_300", ["catenary.overlaps.raise_m=0.2"]),
    ("three_sections_300_double at 250 km/h", "three_sections_300_double", ["run.speed_kmh=250"]),
    ("stitched_three_sections_350 at 250 km/h", "stitched_three_sections_350", ["run.speed_kmh=250"]),
]
if scene_file:
    CASES = [(scene_file.name, str(scene_file), sets)]
KEYS = ["mean_force_N", "std_force_N", "stat_max_force_N", "stat_min_force_N", "max_force_N", "min_force_N",
        "contact_loss_percent", "arcing_percent", "max_support_uplift_m"]


def run(scene, sets, out):
    path = scene if scene.endswith(".toml") else str(root / "scenes" / f"{scene}.toml")
    cmd = [str(exe), "simulate", "-q", path, "-o", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "metrics.json").read_text())


def statistics(metrics):
    out = {}
    for i, p in enumerate(metrics["pantographs"]):
        for k in KEYS:
            out[(i, k)] = p[k]
        for b in p["bands"]:
            out[(i, f"band sd {b['lo_hz']:g}-{b['hi_hz']:g} Hz")] = b["band_std_force_N"]
    return out


print("| case | reach | worst statistic | whole line | window | change | wall time whole / window |")
print("|---|---:|---|---:|---:|---:|---:|")
failed = False
with tempfile.TemporaryDirectory() as tmp:
    for n, (label, scene, sets) in enumerate(CASES):
        whole = run(scene, sets + ["run.moving_window_s=0"], pathlib.Path(tmp) / f"w{n}")
        windowed = run(scene, sets + window, pathlib.Path(tmp) / f"c{n}")
        a, b = statistics(whole), statistics(windowed)
        worst, key = -1.0, None
        for k in a:
            change = abs(b[k] - a[k]) / abs(a[k]) if a[k] != 0 else abs(b[k])
            if change > worst:
                worst, key = change, k
        failed = failed or worst > 0.01
        name = f"p{key[0]} {key[1]}"
        reach = windowed["run"]["moving_window_reach_m"]
        print(f"| {label} | {reach:.0f} m | {name} | {a[key]:.6g} | {b[key]:.6g} | {100 * worst:.3f} % | "
              f"{whole['run']['wall_time_s']:.2f} / {windowed['run']['wall_time_s']:.2f} s |")
sys.exit(1 if failed else 0)
