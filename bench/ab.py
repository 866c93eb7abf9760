#!/usr/bin/env python3
"""Two or more option sets of one chapter, timed side by side: which is faster, as ratios.

On a noisy machine two runs minutes apart can differ by 15 %, more than most changes one wants to
judge.  This runs the variants INTERLEAVED (A B C A B C ... for --rounds rounds) on the benchmark
scene (the CT, 512 x 512) and its views (view 0 and --views more, the same ones as
bench/compare_vtk.py draws from --seed), and reports per view the median of the per-round
medians of each variant and its ratio to the first variant (lower is faster).  It also checks
that every variant made the same image as the first (the 8-bit PNGs): the variants this is for
change the speed, not the picture; a difference is reported ("NO", exit status 2), not hidden.

Writes RESULTS/NAME.md (also printed) and RESULTS/NAME.jsonl (every raw JSON line); progress
goes to stderr.

Example (from the repository root; docs/06, "Tiles"):
  /usr/bin/python3 bench/ab.py --build-dir build/release --chapter '06_*' --steps 1.0 --views 5 \\
      --variant '8 x 8=--tile-pixels 8' --variant 'rows=--tiles off' --variant '32 x 32=' --name ab_tiles

Two builds of the same chapter, e.g. the code before a change (a worktree of the last commit,
built in build-before) and after it: --variant-build gives a variant its own build folder.
  /usr/bin/python3 bench/ab.py --chapter '06_*' --steps 1.0 --views 2 --threads 1 \\
      --variant 'before=' --variant-build 'before=../before/build' --variant 'after=' --name ab_change
"""
import argparse
import collections
import json
import os
import shlex
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_vtk  # noqa: E402  (views, binaries, machine description, PNG reading)

REPO = compare_vtk.REPO

# One line of the table: a variant in one view at one step, against the baseline.
Line = collections.namedtuple("Line", "step view azimuth elevation label ms ratio best best_ratio same")


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--chapter", required=True, help="chapter folder glob, e.g. '06_*'")
    p.add_argument("--variant", action="append", default=[], metavar="'LABEL=OPTIONS'",
                   help="a label and the chapter options of one variant (repeat; the first is the baseline)")
    p.add_argument("--variant-build", action="append", default=[], metavar="'LABEL=DIR'",
                   help="run variant LABEL with the chapter built in DIR instead (another build of the code: before "
                        "and after a change)")
    p.add_argument("--options", default="", help="options every variant gets (e.g. '--ray max')")
    p.add_argument("--build-dir", action="append", default=[], metavar="DIR",
                   help="where the chapter binaries are (default: build/release)")
    p.add_argument("--volume", default=os.path.join(REPO, "data", "cranium", "cranium.nhdr"),
                   help="--volume (default: data/cranium/cranium.nhdr)")
    p.add_argument("--steps", default=str(compare_vtk.HALF_SPACING_MM), help="comma-separated steps, mm")
    p.add_argument("--views", type=int, default=0, help="extra views besides view 0 (as compare_vtk.py)")
    p.add_argument("--seed", type=int, default=1, help="seed of the extra views (as compare_vtk.py)")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--frames", type=int, default=5)
    p.add_argument("--width", type=int, default=512)
    p.add_argument("--height", type=int, default=512)
    p.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    p.add_argument("--results", default=os.path.join(REPO, "bench", "results"))
    p.add_argument("--name", default="ab")
    p.add_argument("--work", default=os.path.join(REPO, "build", "bench-work"))
    p.add_argument("--timeout", type=float, default=900.0, help="seconds per run before giving up")
    args = p.parse_args(argv)
    if len(args.variant) < 2:
        p.error("give at least two --variant 'LABEL=OPTIONS'")
    args.variants = []
    for spec in args.variant:
        label, sep, options = spec.partition("=")
        if not sep or not label.strip():
            p.error("--variant %r: write LABEL=OPTIONS (OPTIONS may be empty)" % spec)
        args.variants.append((label.strip(), shlex.split(options)))
    args.variant_builds = {}
    for spec in args.variant_build:
        label, sep, folder = spec.partition("=")
        if not sep or label.strip() not in [label for label, _ in args.variants] or not folder:
            p.error("--variant-build %r: write LABEL=DIR, LABEL one of the --variant labels" % spec)
        args.variant_builds[label.strip()] = folder
    compare_vtk.check_run_options(p, args)
    return args


def run(cmd, timeout):
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
                          timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError("exit %d: %s\n%s" % (proc.returncode, shlex.join(cmd), proc.stderr.strip()))
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv):
    args = parse_args(argv)
    program = compare_vtk.find_binary(args.build_dir, args.chapter)
    if not program:
        sys.exit("ab.py: no chapter %s under %s: build first (cmake --build ...)" % (args.chapter, " or ".join(args.build_dir)))
    programs = {}   # per variant label: its binary
    for label, _ in args.variants:
        if label in args.variant_builds:
            programs[label] = compare_vtk.find_binary([args.variant_builds[label]], args.chapter)
            if not programs[label]:
                sys.exit("ab.py: --variant-build %s: no chapter %s under %s: build it first"
                         % (label, args.chapter, args.variant_builds[label]))
        else:
            programs[label] = program
    if not args.volume.startswith(("sphere:", "shepp-logan:", "box:")) and not os.path.exists(args.volume):
        sys.exit("ab.py: %s is missing: data/get_cranium.sh fetches the CT" % args.volume)
    os.makedirs(args.work, exist_ok=True)
    os.makedirs(args.results, exist_ok=True)
    machine = compare_vtk.machine_info(argv)
    raw = [machine]
    common = shlex.split(args.options)
    the_views = compare_vtk.views(args)
    lines = []
    for step in args.step_list:
        for v, (azimuth, elevation) in enumerate(the_views):
            times = {label: [] for label, _ in args.variants}
            images = {}
            for r in range(args.rounds):
                for i, (label, options) in enumerate(args.variants):
                    out = os.path.join(args.work, "%s_v%d_s%g_%d.png" % (args.name, v, step, i))
                    cmd = [programs[label], "--volume", args.volume, "--width", str(args.width), "--height", str(args.height),
                           "--azimuth", repr(azimuth), "--elevation", repr(elevation), "--step", repr(step),
                           "--threads", str(args.threads), "--frames", str(args.frames), "--out", out] + common + options
                    print("ab.py: step %g view %d round %d/%d: %s" % (step, v, r + 1, args.rounds, label),
                          file=sys.stderr, flush=True)
                    stats = run(cmd, args.timeout)
                    raw.append({"kind": "run", "label": label, "step_mm": step, "view": v, "round": r,
                                "command": shlex.join(cmd), "stats": stats})
                    times[label].append(stats["median_ms"])
                    images[label] = out
            base_label = args.variants[0][0]
            base_ms = statistics.median(times[base_label])
            base_best = min(times[base_label])
            for label, _ in args.variants:
                ms = statistics.median(times[label])
                best = min(times[label])
                rmse, _ = compare_vtk.rgb_error(images[base_label], images[label])
                lines.append(Line(step, v, azimuth, elevation, label, ms, ms / base_ms, best, best / base_best, rmse == 0.0))
    # The table: one line per step, view and variant.
    labels = [label for label, _ in args.variants]
    md = ["# %s: %s" % (args.name, ", ".join(labels)), "",
          "Machine: %d cores, %s, kernel %s; %s; git %s." % (machine["nproc"], machine["cpu"], machine["kernel"],
                                                             machine["date"], machine["git"]),
          "Load average (1, 5, 15 min) at the start %s." % machine["loadavg_start"],
          "Command: `%s`" % machine["command"], "",
          "Program `%s`, options for all: `%s`; %d interleaved rounds of %d frames, %d x %d, %d threads; "
          "time = median of the per-round medians, best = the least of them; ratio = variant / `%s` (lower is "
          "faster)."
          % (os.path.relpath(program, REPO), shlex.join(common), args.rounds, args.frames, args.width, args.height,
             args.threads, labels[0]), ""]
    for label in labels:
        if label in args.variant_builds:
            md += ["Variant `%s` runs `%s` (built %s)." % (label, os.path.relpath(programs[label], REPO),
                                                          compare_vtk.built_time(programs[label])), ""]
    md += ["| step mm | view | variant | median ms | ratio | best ms | best ratio | same image |",
           "|---|---|---|---|---|---|---|---|"]
    for line in lines:
        md.append("| %g | %d (az %g, el %g) | %s | %.1f | %.3f | %.1f | %.3f | %s |"
                  % (line.step, line.view, line.azimuth, line.elevation, line.label, line.ms, line.ratio, line.best,
                     line.best_ratio, "yes" if line.same else "NO"))
    for label in labels[1:]:
        ratios = [line.ratio for line in lines if line.label == label]
        best_ratios = [line.best_ratio for line in lines if line.label == label]
        md.append("")
        md.append("`%s` / `%s`: median %.3f, range %.3f-%.3f over %d cases; best %.3f-%.3f."
                  % (label, labels[0], statistics.median(ratios), min(ratios), max(ratios), len(ratios),
                     min(best_ratios), max(best_ratios)))
    text = "\n".join(md) + "\n"
    with open(os.path.join(args.results, args.name + ".md"), "w") as f:
        f.write(text)
    with open(os.path.join(args.results, args.name + ".jsonl"), "w") as f:
        for item in raw:
            f.write(json.dumps(item) + "\n")
    print(text)
    return 0 if all(line.same for line in lines) else 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
