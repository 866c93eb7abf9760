#!/usr/bin/env python3
"""Charts of the speed-vs-accuracy sweep (bench/sweep.py) for docs/speed_vs_accuracy.md.

    /usr/bin/python3 bench/sweep_plot.py [--csv bench/sweep_results/sweep.csv ...] [--out docs/images]

With several CSVs, the rows of a part (accuracy, ert, speedup, scaling, ch06) and scene that a
later file holds replace those of the earlier ones: a re-run of one part (`sweep.py --only
speedup --csv NEW.csv`) or of some scenes (`--only accuracy --scenes shepp-mip`) charts beside
the full run it updates.

Writes sweep_pareto.png (error against time, one curve per method, the Pareto front),
sweep_convergence.png (error against step, with O(h) and O(h^2) drawn), sweep_ert.png (error and
time against the early-termination threshold), sweep_speedup.png (each acceleration's speed-up),
sweep_scaling.png (time against image and volume size, with the expected slopes) and
sweep_ch06.png (chapter 06 against its baselines, per view), for the parts the CSV holds.
VTK's points, where the sweep measured them, are the dashed curves with crosses: their errors are
against VTK's own converged image, and the Pareto front is drawn over every point, VTK's included.
"""
import argparse
import csv
import math
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE_TITLES = {"shepp-composite": "shepp-logan:256, composite (exact reference)",
                "shepp-mip": "shepp-logan:256, MIP, window 0..1 (exact reference)",
                "shepp-average": "shepp-logan:256, average, window 0..0.4 (exact chord integrals)",
                "ct-composite": "CT, ct-bone composite (converged reference)",
                "ct-mip": "CT, MIP (converged reference)"}


def number(row, key):
    try:
        return float(row[key])
    except (KeyError, TypeError, ValueError):
        return None


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def style(method):
    """VTK's curves (bench/sweep.py, when python3-vtk9 ran) dashed with crosses, apart from ours."""
    if method.startswith("VTK"):
        return dict(fmt="x--", color="black" if "CPU" in method else "dimgrey", label=method + " (own converged ref.)")
    return dict(fmt="o-", color=None, label=method)


def panels(count, height):
    """A grid of up to three charts a row, the unused ones hidden."""
    columns = min(3, count)
    rows = (count + columns - 1) // columns
    fig, axes = plt.subplots(rows, columns, figsize=(6.2 * columns, height * rows), squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def pareto(points):
    """The points no other point beats in both time and error, by increasing time."""
    front, best = [], math.inf
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


def accuracy_rows(rows):
    out = {}
    for r in rows:
        if r.get("part") == "accuracy" and number(r, "median_ms") and number(r, "rmse") is not None:
            out.setdefault(r["scene"], {}).setdefault(r["method"], []).append(r)
    return out


def plot_pareto(rows, out):
    scenes = accuracy_rows(rows)
    if not scenes:
        return None
    fig, axes = panels(len(scenes), 5.2)
    for ax, (scene, methods) in zip(axes, scenes.items()):
        everything = []
        for method, rs in methods.items():
            rs = sorted(rs, key=lambda r: number(r, "step_voxels"))
            t = [number(r, "median_ms") for r in rs]
            e = [max(number(r, "rmse"), 1e-7) for r in rs]
            look = style(method)
            ax.plot(t, e, look["fmt"], ms=4.5 if look["color"] else 3.5, lw=1.2, color=look["color"],
                    label=look["label"])
            everything += list(zip(t, e))
        front = pareto(everything)
        ax.step([p[0] for p in front], [p[1] for p in front], "k--", where="post", lw=1.0, alpha=0.7,
                label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("time per frame, ms (median)")
        ax.set_ylabel("RMSE against the reference (RGB)")
        ax.set_title(SCENE_TITLES.get(scene, scene), fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7)
    fig.suptitle("Error against time: each point a step (0.1 .. 4 voxels); lower left is better", fontsize=11)
    fig.tight_layout()
    path = os.path.join(out, "sweep_pareto.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_convergence(rows, out):
    scenes = accuracy_rows(rows)
    if not scenes:
        return None
    fig, axes = panels(len(scenes), 5.2)
    for ax, (scene, methods) in zip(axes, scenes.items()):
        anchor = None
        for method, rs in methods.items():
            rs = sorted(rs, key=lambda r: number(r, "step_voxels"))
            h = [number(r, "step_voxels") for r in rs]
            e = [max(number(r, "rmse"), 1e-7) for r in rs]
            look = style(method)
            ax.plot(h, e, look["fmt"], ms=4.5 if look["color"] else 3.5, lw=1.2, color=look["color"],
                    label=look["label"])
            if method == "trilinear" and len(h) > 2:
                anchor = (h[len(h) // 2], e[len(e) // 2])
        if anchor:
            hs = [0.1, 4.0]
            for order, dash in [(1, ":"), (2, "-.")]:
                ax.plot(hs, [anchor[1] * (x / anchor[0]) ** order for x in hs], "k" + dash, lw=1.0,
                        label="O(h)" if order == 1 else "O(h²)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("step h, voxels (of the smallest spacing)")
        ax.set_ylabel("RMSE against the reference (RGB)")
        ax.set_title(SCENE_TITLES.get(scene, scene), fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7)
    fig.suptitle("Error against step, with the slopes O(h) and O(h²) through the trilinear curve", fontsize=11)
    fig.tight_layout()
    path = os.path.join(out, "sweep_convergence.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_ert(rows, out):
    data = {}
    for r in rows:
        if r.get("part") == "ert" and number(r, "median_ms"):
            data.setdefault(r["scene"], []).append(r)
    if not data:
        return None
    fig, axes = plt.subplots(1, len(data), figsize=(6.2 * len(data), 4.8), squeeze=False)
    for ax, (scene, rs) in zip(axes[0], data.items()):
        rs = sorted(rs, key=lambda r: number(r, "ert"))
        eps = [max(number(r, "ert"), 3e-5) for r in rs]   # 0 drawn at the left edge
        ax.plot(eps, [max(number(r, "max"), 1e-7) for r in rs], "o-", label="max error against the reference")
        ax.plot(eps, [max(number(r, "rmse"), 1e-7) for r in rs], "s-", label="RMSE against the reference")
        if all(number(r, "ert_max") is not None for r in rs):
            ax.plot(eps[1:], [max(number(r, "ert_max"), 1e-7) for r in rs[1:]], "^-",
                    label="max change from ε = 0 (termination alone)")
        ax.plot(eps[1:], eps[1:], "k--", lw=1, label="bound ε·c_max (c_max = 1)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("ε (stop at A ≥ 1 − ε; leftmost point: ε = 0)")
        ax.set_ylabel("error against the reference")
        ax2 = ax.twinx()
        ax2.plot(eps, [number(r, "median_ms") for r in rs], "d:", color="tab:red", label="time")
        ax2.set_ylabel("time per frame, ms", color="tab:red")
        ax.set_title(SCENE_TITLES.get(scene, scene), fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        lines = ax.get_legend_handles_labels()
        lines2 = ax2.get_legend_handles_labels()
        ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=7, loc="upper left")
    fig.suptitle("Early ray termination: error and time against ε (chapter 04, default step)", fontsize=11)
    fig.tight_layout()
    path = os.path.join(out, "sweep_ert.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_speedup(rows, out):
    data = {}
    for r in rows:
        if r.get("part") == "speedup" and number(r, "median_ms"):
            data.setdefault(r["scene"], []).append(r)
    if not data:
        return None
    heights = [len({r["method"] for r in rs}) + 2 for rs in data.values()]   # a panel's height by its rows
    fig, axes = plt.subplots(len(data), 1, figsize=(9, 0.26 * sum(heights) + 0.6), squeeze=False,
                             gridspec_kw={"height_ratios": heights})
    titles = {"ct-composite": "the CPU chapters, composite (ct-bone)", "ct-max": "the CPU chapters, MIP",
              "ct-composite-gpu": "chapter 07 on llvmpipe, composite (ct-bone)", "ct-max-gpu": "chapter 07 on llvmpipe, MIP"}
    for ax, (scene, rs) in zip(axes[:, 0], data.items()):
        methods = []
        for r in rs:
            if r["method"] not in methods:
                methods.append(r["method"])
        # Both thread counts over the first row at one thread: the second bar of a row adds the
        # second core to the row's accelerations.
        def times_at(threads):
            return {r["method"]: number(r, "median_ms") for r in rs if r.get("threads") in (threads, threads + ".0")}
        base = times_at("1").get(methods[0])
        if not base:
            continue
        for offset, threads in [(-0.2, "1"), (0.2, "2")]:
            times = times_at(threads)
            ys = [i + offset for i in range(len(methods)) if methods[i] in times]
            xs = [base / times[m] for m in methods if m in times]
            ax.barh(ys, xs, height=0.38, label="%s thread%s" % (threads, "s" if threads != "1" else ""))
            for y, x in zip(ys, xs):
                ax.text(x, y, " %.1f×" % x, va="center", fontsize=8)
        ax.set_yticks(range(len(methods)))
        # The acceleration's name; each row's options are in docs/speed_vs_accuracy.md's tables.
        ax.set_yticklabels([re.sub(r" \(.*\)$", "", m) for m in methods], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlabel("speed-up over the first row at one thread")
        ax.set_xlim(0, ax.get_xlim()[1] * 1.12)
        ax.set_title("CT, 512×512, default step: " + titles.get(scene, scene), fontsize=10)
        ax.grid(True, axis="x", alpha=0.25)
        ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    path = os.path.join(out, "sweep_speedup.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_scaling(rows, out):
    data = {}
    for r in rows:
        if r.get("part") == "scaling" and number(r, "median_ms"):
            data.setdefault(r["scene"], {}).setdefault(r["method"], []).append(r)
    if not data:
        return None
    fig, axes = plt.subplots(1, len(data), figsize=(6.2 * len(data), 4.8), squeeze=False)
    for ax, (scene, methods) in zip(axes[0], data.items()):
        slope = 2 if scene == "image side" else 1
        for method, rs in methods.items():
            rs = sorted(rs, key=lambda r: number(r, "side"))
            n = [number(r, "side") for r in rs]
            t = [number(r, "median_ms") for r in rs]
            look = style(method)
            ax.plot(n, t, look["fmt"], color=look["color"], label=method)
            ax.plot([n[0], n[-1]], [t[-1] * (n[0] / n[-1]) ** slope, t[-1]], ":", color="grey", lw=1)
        ax.plot([], [], ":", color="grey", label="slope %d (expected)" % slope)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("image side, pixels (CT composite)" if scene == "image side"
                      else "volume side N (sphere:N MIP, step half a voxel, 256×256)")
        ax.set_ylabel("time per frame, ms")
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8)
    fig.suptitle("Scaling: time ∝ pixels (slope 2 in the side), ∝ N samples per ray (slope 1)", fontsize=11)
    fig.tight_layout()
    path = os.path.join(out, "sweep_scaling.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_ch06(rows, out):
    rs = [r for r in rows if r.get("part") == "ch06" and number(r, "ratio")]
    if not rs:
        return None
    fig, ax = plt.subplots(figsize=(9, 4.2))
    groups = []
    for r in rs:
        key = (r["scene"], r["step_mm"])
        if key not in groups:
            groups.append(key)
    width = 0.8 / len(groups)
    views = []
    for r in rs:
        v = "%s, %s" % (r["azimuth"], r["elevation"])
        if v not in views:
            views.append(v)
    for g, key in enumerate(groups):
        ratios = {"%s, %s" % (r["azimuth"], r["elevation"]): number(r, "ratio") for r in rs
                  if (r["scene"], r["step_mm"]) == key}
        ax.bar([i + (g - len(groups) / 2 + 0.5) * width for i in range(len(views))],
               [ratios.get(v, 0) for v in views], width, label="%s, %s mm" % key)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(range(len(views)))
    ax.set_xticklabels(["az, el = " + v for v in views], fontsize=8)
    ax.set_ylabel("chapter 06 time / baseline time")
    ax.set_title("Chapter 06 against chapter 04 (composite) and chapter 02 (MIP), CT 512×512; below 1 is faster",
                 fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.25)
    fig.tight_layout()
    path = os.path.join(out, "sweep_ch06.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--csv", nargs="+", default=[os.path.join(REPO, "bench", "sweep_results", "sweep.csv")],
                        help="sweep CSVs; a part in a later one replaces that part of the earlier ones")
    parser.add_argument("--out", default=os.path.join(REPO, "docs", "images"))
    args = parser.parse_args()
    rows = []
    for path in args.csv:
        if not os.path.exists(path):
            sys.exit("sweep_plot: %s: no such file (run bench/sweep.py first)" % path)
        new_rows = read(path)
        if not new_rows or "part" not in new_rows[0]:
            sys.exit("sweep_plot: %s: no rows with a 'part' column (not a bench/sweep.py CSV)" % path)
        replaced = {(r["part"], r.get("scene")) for r in new_rows}   # a later file's part and scene replace
        rows = [r for r in rows if (r["part"], r.get("scene")) not in replaced] + new_rows
    os.makedirs(args.out, exist_ok=True)
    for plot in [plot_pareto, plot_convergence, plot_ert, plot_speedup, plot_scaling, plot_ch06]:
        path = plot(rows, args.out)
        if path:
            print("sweep_plot: wrote", path)


if __name__ == "__main__":
    main()
