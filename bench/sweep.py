#!/usr/bin/env python3
"""The speed-vs-accuracy sweep (docs/speed_vs_accuracy.md): every method, time per frame and error.

Parts (--only, comma-separated; all by default):
  accuracy  each method (a chapter binary and its options) at steps of 0.1 .. 4 voxels, on five
            scenes; time per frame (--frames F: the chapter's JSON line, median) and the error of
            its float image (the same run's --out X.exr) against the scene's reference:
              shepp-composite, shepp-mip, shepp-average: the exact image of the analytic phantom
                  (bench/sweep_tool truth, tests/support/ground_truth.h): exact emission-absorption
                  through its piecewise-constant segments with data/tf/phantom.tf; the exact
                  maximum along each ray; its chord integral over the ray's length (chapter 02's
                  average), the last two through a grey window;
              ct-composite, ct-mip: a converged image (chapter 04, resp. 05 --jitter off, at a
                  0.05 mm step without early termination).
            Errors: RMSE, max abs error, PSNR over RGB (bench/sweep_tool compare).
            With python3-vtk9 (and ../shared/tools/vtk_peer), VTK 9.1's two mappers on the CT
            scenes at the same steps, each against its own converged image (VTK at 0.05 mm),
            over its 8-bit picture; --no-vtk leaves them out.
  ert       error and time against the early-termination threshold, at the default step.
  speedup   each acceleration switched on one after the other, one thread, then two (3 interleaved
            rounds, the median of their medians): the CPU chapters, and chapter 07 on llvmpipe.
  scaling   time against image side (128 .. 1024) and against volume side (sphere:64 .. 512);
            VTK's CPU mapper against image side too, when it runs.
  ch06      chapter 06 against chapters 04 (composite) and 02 (MIP) on the benchmark scene, six
            views, steps 0.4785 and 1.0 mm, interleaved.

Writes bench/sweep_results/sweep.csv (--csv to name it), one row per run, progress on stderr;
--scenes picks scenes of the accuracy, ert and speedup parts.
Charts: /usr/bin/python3 bench/sweep_plot.py  (docs/images/sweep_*.png).

    /usr/bin/python3 bench/sweep.py --build-dir build/release          # everything (~10 min)
    /usr/bin/python3 bench/sweep.py --quick                              # a subset (~5 min)

Run it on a quiet machine: every time is a median over frames, but other work still shows.
"""
import argparse
import csv
import json
import os
import statistics
import random
import shlex
import subprocess
import sys
import time

import compare_vtk   # bench/, beside this script: VTK's set-up check (vtk_problem)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CT = os.path.join(REPO, "data", "cranium", "cranium.nhdr")
PHANTOM_TF = os.path.join(REPO, "data", "tf", "phantom.tf")
CT_SPACING_MM = 0.9570312            # the CT's smallest voxel spacing
VTK_METHODS = [("VTK CPU, fixed point", "cpu"), ("VTK GPU, llvmpipe", "gpu")]   # render.py --mapper
VTK_MODES = {"composite": "composite", "max": "mip"}                              # render.py --mode
PHANTOM_SPACING_MM = 200.0 / 255.0   # shepp-logan:256


def log(*parts):
    print("sweep:", *parts, file=sys.stderr, flush=True)


class Sweep:
    def __init__(self, args):
        self.args = args
        os.makedirs(args.work, exist_ok=True)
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

    def run(self, command, timeout_s=900):
        try:
            result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                    timeout=timeout_s)
        except subprocess.TimeoutExpired:
            raise RuntimeError("timed out after %d s: %s" % (timeout_s, " ".join(map(shlex.quote, command))))
        if result.returncode != 0:
            raise RuntimeError("failed (%d): %s\n%s" % (result.returncode, " ".join(map(shlex.quote, command)),
                                                         result.stdout[-2000:]))
        return result.stdout

    def render(self, chapter, options, out, frames):
        """One run: --frames F (one warm-up, F timed) writes the last frame to `out` and prints one
        JSON line, returned as a dict; frames = 0 only renders."""
        command = [self.binary(chapter)] + options + ["--out", out]
        if frames > 0:
            command += ["--frames", str(frames)]
        return self.last_json_line(command)

    def last_json_line(self, command):
        """Runs command; the last line of its output that is a JSON object, as a dict ({} if none)."""
        stats = {}
        for line in self.run(command).splitlines():
            if line.startswith("{"):
                stats = json.loads(line)
        return stats

    def vtk_ready(self):
        """Whether VTK's points can be measured; says once why not."""
        if not hasattr(self, "vtk_skip"):
            a = self.args
            if a.no_vtk:
                self.vtk_skip = "--no-vtk"
            elif not os.path.exists(CT):
                self.vtk_skip = "no CT at %s (data/get_cranium.sh): VTK renders the CT only" % CT
            else:
                self.vtk_skip = compare_vtk.vtk_problem(a.vtk_peer, a.vtk_python, a.vtk_volume)
            if self.vtk_skip:
                log("no VTK points:", self.vtk_skip)
        return not self.vtk_skip

    def render_vtk(self, mapper, mode, options, out, frames):
        """VTK's peer script on the CT with our scene's camera and size (its own options are the same
        words: --width, --height, --azimuth, --elevation); `options` holds ours, of which it takes those."""
        take = {"--width", "--height", "--azimuth", "--elevation"}
        picked = [w for i, w in enumerate(options) if w in take or (i > 0 and options[i - 1] in take)]
        step = options[options.index("--step") + 1]   # the scenes have no --step of their own
        command = [self.args.vtk_python, self.args.vtk_peer, "--input", self.args.vtk_volume, "--mapper", mapper,
                   "--mode", mode, "--sample-distance", step, "--warmup", "1", "--frames", str(max(frames, 1)),
                   "--out", out] + picked
        return self.last_json_line(command)

    def compare(self, image, reference):
        return json.loads(self.run([self.tool(), "compare", image, reference]).strip().splitlines()[-1])

    def record(self, **row):
        self.rows.append(row)
        median = row.get("median_ms")
        log("%5.0fs %-15s %-34s step %-6s %8s ms  rmse %s" % (
            time.time() - self.started, row.get("scene", ""), row.get("method", ""), row.get("step_voxels", ""),
            "%.1f" % median if isinstance(median, (int, float)) else "-",
            "%.3g" % row["rmse"] if isinstance(row.get("rmse"), (int, float)) else "-"))

    def write_csv(self):
        os.makedirs(self.args.results, exist_ok=True)
        path = os.path.join(self.args.results, self.args.csv)
        keys = []
        for row in self.rows:
            keys += [k for k in row if k not in keys]
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=keys)
            writer.writeheader()
            writer.writerows(self.rows)
        return path


# ---- scenes and methods ---------------------------------------------------------------------------
# The names --scenes knows: the accuracy and ert parts' scenes, and the speedup part's (the benchmark
# scene's two ray functions, the CPU chapters and chapter 07).
ACCURACY_SCENES = ["shepp-composite", "shepp-mip", "shepp-average", "ct-composite", "ct-mip"]
SPEEDUP_SCENES = ["ct-composite", "ct-max", "ct-composite-gpu", "ct-max-gpu"]


def scenes(args):
    side = "128" if args.quick else "256"
    view = ["--width", side, "--height", side]
    phantom = ["--volume", "shepp-logan:256", "--azimuth", "30", "--elevation", "20"] + view
    # window: the grey window of max and average, the same for the chapters and the exact image.
    out = [dict(name="shepp-composite", spacing=PHANTOM_SPACING_MM, ray="composite", truth=True,
                options=phantom + ["--tf", PHANTOM_TF]),
           dict(name="shepp-mip", spacing=PHANTOM_SPACING_MM, ray="max", truth=True, window="0,1", options=phantom),
           dict(name="shepp-average", spacing=PHANTOM_SPACING_MM, ray="average", truth=True, window="0,0.4",
                options=phantom)]
    if os.path.exists(CT):
        ct = ["--volume", CT, "--azimuth", "30", "--elevation", "15"] + view
        out += [dict(name="ct-composite", spacing=CT_SPACING_MM, ray="composite", truth=False,
                     options=ct + ["--tf", "ct-bone"]),
                dict(name="ct-mip", spacing=CT_SPACING_MM, ray="max", truth=False, options=ct)]
    else:
        log("no CT at", CT, "(data/get_cranium.sh): the phantom scenes only")
    if args.scenes:
        wanted = args.scenes.split(",")
        out = [scene for scene in out if scene["name"] in wanted]
    return out


def window_options(scene, chapter):
    """The scene's grey window in the chapter's words: chapter 07 calls it --grey."""
    if "window" not in scene:
        return []
    return ["--grey" if chapter.startswith("07") else "--window", scene["window"]]


# Methods: (name, chapter, options) per ray function.  Accuracy runs use --ert 0 unless the method
# is about termination, so that each curve shows one effect.
COMPOSITE_METHODS = [
    ("nearest", "04_front_to_back", ["--interp", "nearest", "--ert", "0"]),
    ("trilinear", "04_front_to_back", ["--ert", "0"]),
    ("trilinear, no opacity correction", "04_front_to_back", ["--no-opacity-correction", "--ert", "0"]),
    ("jitter", "05_making_it_right", ["--jitter", "on", "--ert", "0"]),
    ("pre-integration", "05_making_it_right", ["--jitter", "off", "--preintegrate", "--ert", "0"]),
    ("ERT 1/512 (ch04 default)", "04_front_to_back", []),
    ("skipping + ERT 1/512 (ch06)", "06_making_it_fast", []),
    ("GPU, llvmpipe (ch07)", "07_gpu_raycaster", ["--ert", "0.001953125"]),
]
MIP_METHODS = [
    ("nearest", "05_making_it_right", ["--ray", "max", "--jitter", "off", "--interp", "nearest"]),
    ("trilinear", "05_making_it_right", ["--ray", "max", "--jitter", "off"]),
    ("jitter", "05_making_it_right", ["--ray", "max", "--jitter", "on"]),
    ("voxel-cell skipping (ch02)", "02_sampling", ["--ray", "max"]),
    ("skipping (ch06 --refine-peak off)", "06_making_it_fast", ["--ray", "max", "--refine-peak", "off"]),
    ("skipping + peak refined (ch06)", "06_making_it_fast", ["--ray", "max"]),
    ("GPU, llvmpipe (ch07)", "07_gpu_raycaster", ["--ray", "max"]),
]
AVERAGE_METHODS = [   # chapter 02 alone has the average
    ("nearest", "02_sampling", ["--ray", "average", "--interp", "nearest"]),
    ("trilinear", "02_sampling", ["--ray", "average"]),
]
METHODS = {"composite": COMPOSITE_METHODS, "max": MIP_METHODS, "average": AVERAGE_METHODS}
STEPS_FULL = [0.1, 0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0]   # voxels (of the smallest spacing)
STEPS_QUICK = [0.25, 0.5, 1.0, 2.0, 4.0]


def safe(name):
    return "".join(c if c.isalnum() else "_" for c in name)


def reference_for(sweep, scene):
    path = os.path.join(sweep.args.work, scene["name"] + ("_quick" if sweep.args.quick else "") + "_reference.exr")
    if os.path.exists(path) and not sweep.args.fresh:
        return path
    if scene["truth"]:
        log("reference:", scene["name"], "exact (sweep_tool truth)")
        options = list(scene["options"])
        options[options.index("--volume") + 1] = "shepp-logan:2"   # the analytic phantom: any size
        sweep.run([sweep.tool(), "truth", "--ray", scene["ray"]] + options + window_options(scene, "truth") +
                  ["--out", path])
    else:
        step = "0.1" if sweep.args.quick else "0.05"
        log("reference:", scene["name"], "converged: step %s mm, no early termination" % step)
        if scene["ray"] == "max":
            sweep.render("05_making_it_right", scene["options"] + ["--ray", "max", "--jitter", "off", "--step", step],
                         path, 0)
        else:
            sweep.render("04_front_to_back", scene["options"] + ["--step", step, "--ert", "0"], path, 0)
    return path


def accuracy_sweep(sweep):
    steps = STEPS_QUICK if sweep.args.quick else STEPS_FULL
    frames = 1 if sweep.args.quick else 3
    for scene in scenes(sweep.args):
        reference = reference_for(sweep, scene)
        for name, chapter, options in METHODS[scene["ray"]]:
            if not sweep.binary(chapter):
                log("skip", name, "(no binary for %s)" % chapter)
                continue
            for step_voxels in steps:
                step_mm = step_voxels * scene["spacing"]
                out = os.path.join(sweep.args.work, "%s_%s_%g.exr" % (scene["name"], safe(name), step_voxels))
                try:
                    stats = sweep.render(chapter, scene["options"] + window_options(scene, chapter) + options +
                                         ["--step", "%.6g" % step_mm], out, frames if step_voxels >= 0.35 else 1)
                except RuntimeError as e:
                    log("FAILED", name, str(e).splitlines()[0])
                    break
                error = sweep.compare(out, reference)
                median, samples, threads = stats.get("median_ms"), stats.get("samples", 0), stats.get("threads", 1) or 1
                sweep.record(part="accuracy", scene=scene["name"], method=name, chapter=chapter,
                             step_voxels=step_voxels, step_mm=step_mm, median_ms=median, samples=samples,
                             threads=threads,
                             msamples_per_s_per_core=samples / median / 1e3 / threads if median else "",
                             rmse=error["rmse"], max=error["max"], psnr=error["psnr"])
        if not scene["truth"] and sweep.vtk_ready():
            vtk_accuracy(sweep, scene, steps, frames)
        sweep.write_csv()


def vtk_accuracy(sweep, scene, steps, frames):
    """VTK's points on the CT scenes: each mapper at each step against its own converged image (the
    issue's reading, as bench/compare_vtk.py --accuracy), over VTK's 8-bit picture as shown. The
    phantom scene has none: the peer script knows the CT's two transfer functions only."""
    mode = VTK_MODES[scene["ray"]]
    converged = "0.1" if sweep.args.quick else "0.05"
    for name, mapper in VTK_METHODS:
        reference = os.path.join(sweep.args.work, "%s_vtk_%s%s_reference.png" % (
            scene["name"], mapper, "_quick" if sweep.args.quick else ""))
        try:
            if not os.path.exists(reference) or sweep.args.fresh:
                log("reference:", scene["name"], name, "converged: step %s mm" % converged)
                sweep.render_vtk(mapper, mode, scene["options"] + ["--step", converged], reference, 1)
            for step_voxels in steps:
                step_mm = step_voxels * scene["spacing"]
                out = os.path.join(sweep.args.work, "%s_%s_%g.png" % (scene["name"], safe(name), step_voxels))
                stats = sweep.render_vtk(mapper, mode, scene["options"] + ["--step", "%.6g" % step_mm], out,
                                         frames if step_voxels >= 0.35 else 1)
                if stats.get("median_ms") is None:
                    raise RuntimeError("no time in the output of VTK's script")
                error = sweep.compare(out, reference)
                sweep.record(part="accuracy", scene=scene["name"], method=name, chapter="vtk-" + mapper,
                             step_voxels=step_voxels, step_mm=step_mm, median_ms=stats.get("median_ms"),
                             threads=stats.get("threads"), reference="own converged", rmse=error["rmse"],
                             max=error["max"], psnr=error["psnr"])
        except RuntimeError as e:
            log("FAILED", name, str(e).splitlines()[0])


def ert_sweep(sweep):
    frames = 2 if sweep.args.quick else 5
    for scene in scenes(sweep.args):
        if scene["ray"] != "composite":
            continue
        reference = reference_for(sweep, scene)
        unterminated = None
        for eps in [0.0, 1e-4, 1e-3, 1.0 / 512, 1e-2, 0.02, 0.05, 0.1, 0.2]:
            out = os.path.join(sweep.args.work, "%s_ert_%g.exr" % (scene["name"], eps))
            stats = sweep.render("04_front_to_back", scene["options"] + ["--ert", repr(eps)], out, frames)
            error = sweep.compare(out, reference)
            unterminated = unterminated or out           # eps = 0 comes first
            termination = sweep.compare(out, unterminated)   # the termination's own error (bound eps c_max)
            sweep.record(part="ert", scene=scene["name"], method="ERT", ert=eps, step_voxels=0.5,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"), rmse=error["rmse"],
                         max=error["max"], psnr=error["psnr"], ert_rmse=termination["rmse"],
                         ert_max=termination["max"])
    sweep.write_csv()


def speedup_sweep(sweep):
    """Each acceleration added to the previous ones, at the default step, on the benchmark scene;
    the steps interleaved in rounds, each time the median of the rounds' medians (one run each
    was too noisy on a shared machine to rank neighbours)."""
    frames = 3 if sweep.args.quick else 5
    rounds = 1 if sweep.args.quick else 3
    if not os.path.exists(CT):
        log("no CT at", CT, "(data/get_cranium.sh): no speedup part, it runs on the benchmark scene")
        return
    scene = ["--volume", CT, "--width", "512", "--height", "512"]
    runs = {
        "composite": [
            ("every sample (ch04 --no-skip --ert 0)", "04_front_to_back", ["--no-skip", "--ert", "0"]),
            ("+ early termination (ch04 --no-skip)", "04_front_to_back", ["--no-skip"]),
            ("+ voxel-cell skipping (ch04)", "04_front_to_back", []),
            ("macro cells instead (ch06 --skip cells --ray-bounds off --after-hit cells --tiles off)", "06_making_it_fast",
             ["--skip", "cells", "--ray-bounds", "off", "--after-hit", "cells", "--tiles", "off"]),
            ("+ leaping (ch06 --ray-bounds off --after-hit cells --tiles off)", "06_making_it_fast",
             ["--ray-bounds", "off", "--after-hit", "cells", "--tiles", "off"]),
            ("+ ray bounds (ch06 --after-hit cells --tiles off)", "06_making_it_fast",
             ["--after-hit", "cells", "--tiles", "off"]),
            ("+ sample by sample after the hit (ch06 --tiles off --simd off --approach walk)", "06_making_it_fast",
             ["--tiles", "off", "--simd", "off", "--approach", "walk"]),
            ("+ tiles (ch06 --simd off --approach walk)", "06_making_it_fast", ["--simd", "off", "--approach", "walk"]),
            ("+ four samples at a time (ch06 --approach walk)", "06_making_it_fast", ["--approach", "walk"]),
            ("+ sample by sample from the bounds (ch06)", "06_making_it_fast", []),
        ],
        "max": [
            ("every sample (ch05 --jitter off)", "05_making_it_right", ["--ray", "max", "--jitter", "off"]),
            ("voxel-cell skipping (ch02)", "02_sampling", ["--ray", "max"]),
            ("macro cells, and voxel-cell levels in them (ch06 --skip cells --ray-bounds off --tiles off)", "06_making_it_fast",
             ["--ray", "max", "--skip", "cells", "--refine-peak", "off", "--ray-bounds", "off", "--tiles", "off"]),
            ("+ leaping (ch06 --ray-bounds off --tiles off)", "06_making_it_fast",
             ["--ray", "max", "--refine-peak", "off", "--ray-bounds", "off", "--tiles", "off"]),
            ("+ ray bounds (ch06 --tiles off --approach walk)", "06_making_it_fast",
             ["--ray", "max", "--refine-peak", "off", "--tiles", "off", "--approach", "walk"]),
            ("+ tiles (ch06 --approach walk)", "06_making_it_fast", ["--ray", "max", "--refine-peak", "off", "--approach", "walk"]),
            ("+ sample by sample between the bounds (ch06 --simd off)", "06_making_it_fast",
             ["--ray", "max", "--refine-peak", "off", "--simd", "off"]),
            ("+ four samples at a time (ch06 --refine-peak off)", "06_making_it_fast", ["--ray", "max", "--refine-peak", "off"]),
        ],
    }
    # Chapter 07 on llvmpipe, its own rows (its --threads are llvmpipe's: LP_NUM_THREADS).
    gpu = "07_gpu_raycaster"
    runs["composite-gpu"] = [
        ("every sample (ch07 --skip off --ray-bounds off --ert 0)", gpu, ["--skip", "off", "--ray-bounds", "off", "--ert", "0"]),
        ("+ early termination (ch07 --skip off --ray-bounds off)", gpu, ["--skip", "off", "--ray-bounds", "off"]),
        ("+ macro cells (ch07 --ray-bounds off)", gpu, ["--ray-bounds", "off"]),
        ("+ ray bounds (ch07)", gpu, []),
    ]
    runs["max-gpu"] = [
        ("every sample (ch07 --ray max --skip off --ray-bounds off)", gpu, ["--ray", "max", "--skip", "off", "--ray-bounds", "off"]),
        ("+ macro cells (ch07 --ray max --ray-bounds off)", gpu, ["--ray", "max", "--ray-bounds", "off"]),
        ("+ ray bounds (ch07 --ray max)", gpu, ["--ray", "max"]),
    ]
    wanted = sweep.args.scenes.split(",") if sweep.args.scenes else SPEEDUP_SCENES
    for ray, steps in runs.items():
        if "ct-" + ray not in wanted:
            continue
        for threads in ["1", "2"]:
            steps_built = [(name, chapter, options) for name, chapter, options in steps if sweep.binary(chapter)]
            times = {name: [] for name, _, _ in steps_built}
            samples = {}
            for _ in range(rounds):
                for name, chapter, options in steps_built:
                    stats = sweep.render(chapter, scene + options + ["--threads", threads],
                                         os.path.join(sweep.args.work, "speedup.png"), frames)
                    if stats.get("median_ms") is not None:
                        times[name].append(stats["median_ms"])
                    samples[name] = stats.get("samples")
            for name, chapter, _ in steps_built:
                sweep.record(part="speedup", scene="ct-" + ray, method=name, chapter=chapter, threads=int(threads),
                             step_voxels=0.5, median_ms=statistics.median(times[name]) if times[name] else None,
                             samples=samples.get(name))
    sweep.write_csv()


def scaling_sweep(sweep):
    frames = 2 if sweep.args.quick else 5
    volume = ["--volume", CT] if os.path.exists(CT) else ["--volume", "shepp-logan:128"]
    for chapter in ["04_front_to_back", "06_making_it_fast"]:
        for side in ([128, 256, 512] if sweep.args.quick else [128, 256, 512, 1024]):
            stats = sweep.render(chapter, volume + ["--width", str(side), "--height", str(side)],
                                 os.path.join(sweep.args.work, "scaling.png"), frames)
            sweep.record(part="scaling", scene="image side", method=chapter, side=side,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"))
    if sweep.vtk_ready():
        for side in ([128, 256, 512] if sweep.args.quick else [128, 256, 512, 1024]):
            options = ["--width", str(side), "--height", str(side), "--step", "%.7g" % (CT_SPACING_MM / 2)]
            try:
                stats = sweep.render_vtk("cpu", "composite", options, os.path.join(sweep.args.work, "scaling_vtk.png"),
                                         frames)
            except RuntimeError as e:
                log("FAILED VTK scaling", str(e).splitlines()[0])
                break
            sweep.record(part="scaling", scene="image side", method=VTK_METHODS[0][0], side=side,
                         median_ms=stats.get("median_ms"))
    for chapter, options in [("05_making_it_right", ["--ray", "max", "--jitter", "off"]),
                             ("06_making_it_fast", ["--ray", "max"])]:
        for n in ([64, 128, 256] if sweep.args.quick else [64, 128, 256, 384, 512]):
            # Step half a voxel: the samples per ray, and so the time, grow as N.
            stats = sweep.render(chapter, ["--volume", "sphere:%d" % n, "--width", "256", "--height", "256",
                                           "--step", "%.6g" % (0.5 * 200.0 / (n - 1))] + options,
                                 os.path.join(sweep.args.work, "scaling.png"), frames)
            sweep.record(part="scaling", scene="volume side", method=chapter, side=n,
                         median_ms=stats.get("median_ms"), samples=stats.get("samples"))
    sweep.write_csv()


def chapter06_sweep(sweep):
    """Chapter 06 against its baselines on the benchmark scene (../shared/tools/vtk_peer/README.md):
    the CT at 512 x 512, steps 0.4785 and 1.0 mm, ct-bone composite against chapter 04 and the
    grey MIP against chapter 02, from the front and 5 more views, A B A B over the rounds, the
    median of the per-round medians."""
    if not os.path.exists(CT):
        log("no CT at", CT, "(data/get_cranium.sh): no ch06 part, it runs on the benchmark scene")
        return
    rng = random.Random(6)
    views = [(0.0, 0.0)] + [(round(rng.uniform(-180, 180), 1), round(rng.uniform(-60, 60), 1)) for _ in range(5)]
    if sweep.args.quick:
        views = views[:2]
    frames, rounds = (3, 1) if sweep.args.quick else (5, 2)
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
                    for who, chapter, extra in [("baseline", baseline, base_options),
                                                ("ch06", "06_making_it_fast", options)]:
                        stats = sweep.render(chapter, scene + extra, os.path.join(sweep.args.work, "ch06_vs.png"), frames)
                        times[who].append(stats["median_ms"])
                        samples[who] = stats.get("samples")
                median = {k: sorted(v)[len(v) // 2] for k, v in times.items()}
                sweep.record(part="ch06", scene="ct-" + mode, method="ch06 vs " + baseline, step_mm=float(step),
                             azimuth=azimuth, elevation=elevation, median_ms=median["ch06"],
                             baseline_ms=median["baseline"], ratio=median["ch06"] / median["baseline"],
                             samples=samples["ch06"], baseline_samples=samples["baseline"])
    sweep.write_csv()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", default=os.path.join(REPO, "build", "release"))
    parser.add_argument("--work", default=os.path.join(REPO, "build", "sweep_work"), help="scratch images")
    parser.add_argument("--results", default=os.path.join(REPO, "bench", "sweep_results"))
    parser.add_argument("--csv", default="sweep.csv", help="file name of the results in --results")
    parser.add_argument("--quick", action="store_true", help="fewer steps and views, smaller images, fewer frames")
    parser.add_argument("--fresh", action="store_true", help="remake the references")
    parser.add_argument("--only", default="accuracy,ert,speedup,scaling,ch06",
                        help="comma-separated parts: accuracy, ert, speedup, scaling, ch06")
    parser.add_argument("--scenes", default="", help="comma-separated scenes of the accuracy and ert parts "
                        "(default: all): shepp-composite, shepp-mip, shepp-average, ct-composite, ct-mip; "
                        "and of the speedup part: ct-composite, ct-max, ct-composite-gpu, ct-max-gpu")
    parser.add_argument("--no-vtk", action="store_true", help="leave out VTK's points")
    parser.add_argument("--vtk-peer", default=os.path.join(os.path.dirname(REPO), "shared", "tools", "vtk_peer",
                                                           "render.py"),
                        help="VTK's script (default: REPO/../shared/tools/vtk_peer/render.py)")
    parser.add_argument("--vtk-python", default="/usr/bin/python3", help="interpreter that has python3-vtk9")
    parser.add_argument("--vtk-volume", default=os.path.join(REPO, "build", "bench-data", "cranium.nrrd"),
                        help="VTK's copy of the CT; made by the peer's get_cranium.sh when missing")
    args = parser.parse_args()
    unknown = [name for name in args.scenes.split(",") if name and name not in ACCURACY_SCENES + SPEEDUP_SCENES]
    if unknown:
        parser.error("unknown scene %s (expected %s)" % (", ".join(unknown), ", ".join(dict.fromkeys(ACCURACY_SCENES + SPEEDUP_SCENES))))
    args.build_dir = os.path.abspath(args.build_dir)
    sweep = Sweep(args)
    with open("/proc/loadavg") as f:
        log("load average at the start:", f.read().split()[:3])
    parts = {"accuracy": accuracy_sweep, "ert": ert_sweep, "speedup": speedup_sweep, "scaling": scaling_sweep,
             "ch06": chapter06_sweep}
    for name in args.only.split(","):
        if name not in parts:
            sys.exit("sweep: unknown part '%s' (expected %s)" % (name, ", ".join(parts)))
        parts[name](sweep)
    path = sweep.write_csv()
    with open("/proc/loadavg") as f:
        log("load average at the end:", f.read().split()[:3])
    log("wrote %s (%d rows) in %.0f s" % (path, len(sweep.rows), time.time() - sweep.started))


if __name__ == "__main__":
    main()
