#!/usr/bin/env python3
"""The speed-vs-accuracy sweep (docs/speed_vs_accuracy.md): every method, time per frame and error.

For each scene below, renders each method (a chapter binary with options) at a range of steps,
measuring the time per frame (--frames F: the median, one JSON line from the chapter) and the
error of its float image (--out X.exr) against the scene's reference:
  * phantoms: the exact image (bench/sweep_tool truth: chord integrals, exact MIP, exact
    emission-absorption through the piecewise-constant phantom; tests/support/ground_truth.h);
  * the CT: a converged image (chapter 04, step 0.05 mm, no early termination).
Errors are RMSE, max abs error and PSNR over RGB (bench/sweep_tool compare).  Then the scaling
runs: time against image side (128 .. 1024) and against volume side (64 .. 512).

Writes bench/sweep_results/sweep.csv (one row per run) and prints progress to stderr; charts:
bench/sweep_plot.py (docs/images/sweep_*.png).

    /usr/bin/python3 bench/sweep.py --build-dir build/release          # the full sweep (~20 min)
    /usr/bin/python3 bench/sweep.py --quick                              # a subset (~3 min)
    /usr/bin/python3 bench/sweep_plot.py                                 # the charts

Run it on a quiet machine: times are medians of F frames, but other processes still show.
"""
import argparse
import csv
import json
import os
import shlex
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CT = os.path.join(REPO, "data", "cranium", "cranium.nhdr")
CT_SPACING_MM = 0.9570312            # the CT's smallest voxel spacing
PHANTOM_SPACING_MM = 200.0 / 255.0   # shepp-logan:256


def log(*parts):
    print("sweep:", *parts, file=sys.stderr, flush=True)


class Sweep:
    def __init__(self, args):
        self.args = args
        self.work = os.path.join(args.work)
        os.makedirs(self.work, exist_ok=True)
        self.rows = []
        self.started = time.time()

    def binary(self, chapter):
        path = os.path.join(self.args.build_dir, "chapters", chapter, "ch" + chapter)
        return path if os.access(path, os.X_OK) else None

    def tool(self):
        path = os.path.join(self.args.build_dir, "tests", "ch06", "sweep_tool")
        if not os.access(path, os.X_OK):
            sys.exit("sweep: %s is missing: cmake --build %s --target sweep_tool" % (path, self.args.build_dir))
        return path

    def run(self, command):
        result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if result.returncode != 0:
            raise RuntimeError("failed (%d): %s\n%s" % (result.returncode, " ".join(map(shlex.quote, command)),
                                                         result.output[-2000:]))
        return result.stdout

    def render(self, chapter, options, out, frames):
        """Renders once to `out` and times `frames` frames; returns the chapter's JSON line."""
        program = self.binary(chapter)
        self.run([program] + options + ["--out", out])
        stats = {}
        if frames > 0:
            lines = self.run([program] + options + ["--frames", str(frames), "--out", out + ".timed.png"])
            for line in lines.splitlines():
                if line.startswith("{"):
                    stats = json.loads(line)
        return stats

    def compare(self, image, reference):
        return json.loads(self.run([self.tool(), "compare", image, reference]).strip().splitlines()[-1])

    def record(self, **row):
        self.rows.append(row)
        log("%6.0fs  %-16s %-28s step %-8s %9s ms  rmse %s" % (
            time.time() - self.started, row.get("scene", ""), row.get("method", ""), row.get("step_voxels", ""),
            "%.1f" % row["median_ms"] if row.get("median_ms") not in (None, "") else "-",
            "%.3g" % row["rmse"] if row.get("rmse") not in (None, "") else "-"))

    def write_csv(self):
        path = os.path.join(self.args.results, self.args.csv)
        os.makedirs(self.args.results, exist_ok=True)
        keys = []
        for row in self.rows:
            for k in row:
                if k not in keys:
                    keys.append(k)
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=keys)
            writer.writeheader()
            for row in self.rows:
                writer.writerow(row)
        log("wrote", path, "(%d rows)" % len(self.rows))


# ---- scenes and methods ---------------------------------------------------------------------------
# A scene: the volume and view every method renders, and how its reference is made.
def scenes(args):
    side = 128 if args.quick else 256
    view = ["--width", str(side), "--height", str(side)]
    out = [
        dict(name="shepp-composite", spacing=PHANTOM_SPACING_MM, reference="truth",
             options=["--volume", "shepp-logan:256", "--ray", "composite", "--tf",
                      os.path.join(REPO, "bench", "sweep_shepp.tf"), "--azimuth", "30", "--elevation", "20"] + view),
    ]
    if os.path.exists(CT):
        ct = ["--volume", CT, "--azimuth", "0", "--elevation", "0"] + view
        out += [dict(name="ct-composite", spacing=CT_SPACING_MM, reference="converged",
                     options=ct + ["--ray", "composite", "--tf", "ct-bone"]),
                dict(name="ct-mip", spacing=CT_SPACING_MM, reference="converged",
                     options=ct + ["--ray", "max", "--tf", "grey"])]
    else:
        log("no CT at", CT, "(data/get_cranium.sh): phantom scenes only")
    return out


# A method: a chapter and its options; `composite_only` methods are skipped for MIP scenes.
METHODS = [
    dict(name="nearest", chapter="04_front_to_back", options=["--interp", "nearest", "--ert", "0"]),
    dict(name="trilinear", chapter="04_front_to_back", options=["--interp", "linear", "--ert", "0"]),
    dict(name="trilinear, no opacity correction", chapter="05_making_it_right",
         options=["--opacity-correction", "off"], composite_only=True),
    dict(name="jitter", chapter="05_making_it_right", options=["--jitter", "on"]),
    dict(name="pre-integration", chapter="05_making_it_right", options=["--preintegrate", "on"],
         composite_only=True),
    dict(name="ERT 0.01", chapter="04_front_to_back", options=["--ert", "0.01"], composite_only=True),
    dict(name="skipping + ERT 0.01 (ch06)", chapter="06_making_it_fast", options=["--ert", "0.01"]),
    dict(name="GPU llvmpipe (ch07)", chapter="07_gpu_raycaster", options=["--ert", "0.01"]),
]

STEPS_FULL = [0.1, 0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0]   # in voxels (smallest spacing)
STEPS_QUICK = [0.25, 0.5, 1.0, 2.0, 4.0]


def reference_for(sweep, scene):
    path = os.path.join(sweep.work, scene["name"] + "_reference.exr")
    if os.path.exists(path) and not sweep.args.fresh:
        return path
    if scene["reference"] == "truth":
        options = [o for o in scene["options"]]
        log("reference:", scene["name"], "exact (sweep_tool truth)")
        i = options.index("--volume")
        options[i + 1] = "shepp-logan:2"   # the analytic phantom; the grid size does not matter
        sweep.run([sweep.tool(), "truth"] + options + ["--out", path])
    else:
        step = 0.1 if sweep.args.quick else 0.05
        log("reference:", scene["name"], "converged (chapter 04, step %g mm, no early termination)" % step)
        sweep.render("04_front_to_back", scene["options"] + ["--step", str(step), "--ert", "0"], path, 0)
    return path


def accuracy_sweep(sweep):
    steps = STEPS_QUICK if sweep.args.quick else STEPS_FULL
    frames = 2 if sweep.args.quick else 5
    for scene in scenes(sweep.args):
        reference = reference_for(sweep, scene)
        mip = "max" in scene["options"]
        for method in METHODS:
            if mip and method.get("composite_only"):
                continue
            if not sweep.binary(method["chapter"]):
                log("skip", method["name"], "(no binary for", method["chapter"] + ")")
                continue
            for step_voxels in steps:
                step_mm = step_voxels * scene["spacing"]
                out = os.path.join(sweep.work, "%s_%s_%g.exr" % (scene["name"], method["name"].replace(" ", "_")
                                                                  .replace(",", "").replace("(", "").replace(")", ""), step_voxels))
                # The finest steps are slow: time them with fewer frames.
                n = frames if step_voxels >= 0.35 else max(1, frames // 2)
                try:
                    stats = sweep.render(method["chapter"], scene["options"] + method["options"] +
                                         ["--step", "%.6g" % step_mm], out, n)
                except RuntimeError as e:
                    log("FAILED", method["name"], str(e).splitlines()[0])
                    continue
                error = sweep.compare(out, reference)
                samples = stats.get("samples", 0)
                threads = stats.get("threads", 1) or 1
                median = stats.get("median_ms")
                sweep.record(kind="accuracy", scene=scene["name"], method=method["name"], chapter=method["chapter"],
                             step_voxels=step_voxels, step_mm=step_mm, median_ms=median, min_ms=stats.get("min_ms"),
                             samples=samples, threads=threads,
                             msamples_per_s_per_core=(samples / median / 1e3 / threads) if median else "",
                             rmse=error["rmse"], max=error["max"], psnr=error["psnr"])
            sweep.write_csv()


def ert_sweep(sweep):
    """Error and time against the early-termination threshold, at the default step."""
    frames = 2 if sweep.args.quick else 5
    for scene in scenes(sweep.args):
        if "max" in scene["options"]:
            continue
        reference = reference_for(sweep, scene)
        for eps in [0.0, 1e-4, 1e-3, 1e-2, 0.05, 0.1, 0.2]:
            out = os.path.join(sweep.work, "%s_ert_%g.exr" % (scene["name"], eps))
            stats = sweep.render("04_front_to_back", scene["options"] + ["--ert", str(eps)], out, frames)
            error = sweep.compare(out, reference)
            sweep.record(kind="ert", scene=scene["name"], method="ERT", ert=eps, step_voxels=0.5,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"), rmse=error["rmse"],
                         max=error["max"], psnr=error["psnr"])
    sweep.write_csv()


def speedup_sweep(sweep):
    """Each acceleration alone, at the default step: the same scene with and without it."""
    frames = 3 if sweep.args.quick else 7
    runs = [("no acceleration (ch04, ERT 0, 1 thread)", "04_front_to_back", ["--ert", "0", "--threads", "1"]),
            ("ERT 0.01 (ch04, 1 thread)", "04_front_to_back", ["--ert", "0.01", "--threads", "1"]),
            ("ERT + skipping (ch06, 1 thread)", "06_making_it_fast", ["--ert", "0.01", "--threads", "1"]),
            ("ERT + skipping + 2 threads (ch06)", "06_making_it_fast", ["--ert", "0.01", "--threads", "2"]),
            ("ch06, rows instead of tiles (2 threads)", "06_making_it_fast",
             ["--ert", "0.01", "--threads", "2", "--tiles", "off"])]
    for scene in scenes(sweep.args):
        for name, chapter, options in runs:
            if not sweep.binary(chapter):
                continue
            out = os.path.join(sweep.work, "speedup.png")
            try:
                stats = sweep.render(chapter, scene["options"] + options, out, frames)
            except RuntimeError as e:
                log("FAILED", name, str(e).splitlines()[0])
                continue
            sweep.record(kind="speedup", scene=scene["name"], method=name, chapter=chapter, step_voxels=0.5,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"),
                         threads=stats.get("threads"))
    sweep.write_csv()


def scaling_sweep(sweep):
    """Time against image side (the CT, or shepp-logan) and against volume side (sphere:N)."""
    frames = 2 if sweep.args.quick else 5
    volume = ["--volume", CT] if os.path.exists(CT) else ["--volume", "shepp-logan:128"]
    sides = [128, 256, 512] if sweep.args.quick else [128, 256, 512, 1024]
    for chapter in ["04_front_to_back", "06_making_it_fast"]:
        if not sweep.binary(chapter):
            continue
        for side in sides:
            out = os.path.join(sweep.work, "scaling.png")
            stats = sweep.render(chapter, volume + ["--tf", "ct-bone" if os.path.exists(CT) else "grey",
                                                    "--width", str(side), "--height", str(side)], out, frames)
            sweep.record(kind="image_size", scene="image side", method=chapter, side=side,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"))
        for n in ([64, 128, 256] if sweep.args.quick else [64, 128, 256, 384, 512]):
            out = os.path.join(sweep.work, "scaling.png")
            # Step half a voxel: samples per ray, and so time, grow as N.
            stats = sweep.render(chapter, ["--volume", "sphere:%d" % n, "--ray", "max", "--tf", "grey",
                                           "--width", "256", "--height", "256",
                                           "--step", "%.6g" % (0.5 * 200.0 / (n - 1))], out, frames)
            sweep.record(kind="volume_size", scene="volume side", method=chapter, side=n,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"))
    sweep.write_csv()


def chapter06_sweep(sweep):
    """Chapter 06 against its baselines on the benchmark scene (../shared/tools/vtk_peer/README.md):
    the CT at 512 x 512, steps 0.4785 and 1.0 mm, ct-bone composite against chapter 04 and grey MIP
    against chapter 02, from the front (azimuth 0, elevation 0) and 5 more views; interleaved A B A B
    over the rounds, the median of the per-round medians."""
    if not os.path.exists(CT):
        log("chapter 06 sweep: no CT")
        return
    import random
    rng = random.Random(6)
    views = [(0.0, 0.0)] + [(round(rng.uniform(-180, 180), 1), round(rng.uniform(-60, 60), 1)) for _ in range(5)]
    if sweep.args.quick:
        views = views[:2]
    frames, rounds = (3, 1) if sweep.args.quick else (5, 3)
    pairs = [("composite", "04_front_to_back", ["--tf", "ct-bone"], ["--tf", "ct-bone"]),
             ("max", "02_sampling", ["--ray", "max"], ["--ray", "max"])]
    for step in ["0.4785156", "1.0"]:
        for mode, baseline, base_options, options in pairs:
            for azimuth, elevation in views:
                scene = ["--volume", CT, "--width", "512", "--height", "512", "--step", step,
                         "--azimuth", str(azimuth), "--elevation", str(elevation)]
                times = {"ch06": [], "baseline": []}
                samples = {}
                for _ in range(rounds):
                    for who, chapter, extra in [("baseline", baseline, base_options), ("ch06", "06_making_it_fast", options)]:
                        stats = sweep.render(chapter, scene + extra, os.path.join(sweep.work, "ch06_vs.png"), frames)
                        times[who].append(stats["median_ms"])
                        samples[who] = stats.get("samples")
                b, c = sorted(times["baseline"])[len(times["baseline"]) // 2], sorted(times["ch06"])[len(times["ch06"]) // 2]
                sweep.record(kind="ch06_vs_baseline", scene="ct-%s" % mode, method="ch06 vs " + baseline,
                             step_mm=float(step), azimuth=azimuth, elevation=elevation, median_ms=c,
                             baseline_ms=b, ratio=c / b, samples=samples["ch06"], baseline_samples=samples["baseline"])
    sweep.write_csv()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", default=os.path.join(REPO, "build", "release"))
    parser.add_argument("--work", default=os.path.join(REPO, "build", "sweep_work"), help="scratch images")
    parser.add_argument("--results", default=os.path.join(REPO, "bench", "sweep_results"))
    parser.add_argument("--csv", default="sweep.csv", help="file name of the results in --results")
    parser.add_argument("--quick", action="store_true", help="fewer steps, smaller images, fewer frames")
    parser.add_argument("--fresh", action="store_true", help="remake the references")
    parser.add_argument("--only", default="accuracy,ert,speedup,scaling,ch06",
                        help="comma-separated parts: accuracy, ert, speedup, scaling, ch06")
    args = parser.parse_args()
    args.build_dir = os.path.abspath(args.build_dir)
    sweep = Sweep(args)
    parts = args.only.split(",")
    if "accuracy" in parts:
        accuracy_sweep(sweep)
    if "ert" in parts:
        ert_sweep(sweep)
    if "speedup" in parts:
        speedup_sweep(sweep)
    if "scaling" in parts:
        scaling_sweep(sweep)
    if "ch06" in parts:
        chapter06_sweep(sweep)
    sweep.write_csv()
    log("done in %.0f s" % (time.time() - sweep.started))


if __name__ == "__main__":
    main()
