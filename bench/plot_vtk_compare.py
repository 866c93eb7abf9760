#!/usr/bin/env python3
"""Chart of bench/compare_vtk.py's results: ours vs VTK per row, and the ratio against its target.

  /usr/bin/python3 bench/plot_vtk_compare.py [--jsonl bench/results/vtk_compare.jsonl ...]
                                             [--out docs/images/bench_vtk_compare.png]

Top: median frame time (ms) of ours and of VTK for every measured row and step (view 0, the
benchmark's anterior view; --all-views for every view).
Bottom: the ratio ours / VTK (lower is faster; green: meets its target, red: misses it), with
each row's target as a black bar across it.
Where several files measure the same row, step and view, the chart shows the latest run's (by
the date each file records), so that bench/results/ with all its runs charts the current figures.
"""
import argparse
import glob
import json
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def vtk_kind(summary):
    """cpu or gpu: the row's render.py --mapper (older files: from the mapper's class name)."""
    if summary.get("vtk_option"):
        return summary["vtk_option"]
    mapper = summary.get("vtk_mapper") or ""
    return "gpu" if "GPU" in mapper else "cpu" if "FixedPoint" in mapper else "—"


def latest_rows(runs, all_views=False):
    """The rows to chart from several compare_vtk.py runs (each a list of its .jsonl records):
    every measured summary of view 0 (or of every view), and where two runs measured the same row,
    step and view, the one of the later run by its machine record's date ("YYYY-MM-DD HH:MM UTC",
    which sorts as text; a later file wins a tie).  Returns (rows in chNN, step, view order, the
    machine records of the runs that gave a row)."""
    chosen = {}   # (row, step, view) -> (date, order, summary)
    machine_of = []
    for order, records in enumerate(runs):
        machine = next((r for r in records if r.get("kind") == "machine"), {})
        machine_of.append(machine)
        date = machine.get("date", "")
        for r in records:
            if r.get("kind") != "summary" or (r.get("ours_median_ms") is None and r.get("vtk_median_ms") is None):
                continue
            if not all_views and r.get("view") != 0:
                continue
            key = (r["row"], r["step_mm"], r["view"])
            if key not in chosen or (date, order) >= chosen[key][:2]:
                chosen[key] = (date, order, r)
    rows = sorted((c[2] for c in chosen.values()), key=lambda r: (r["row"], r["step_mm"], r["view"]))
    return rows, [machine_of[order] for order in sorted({c[1] for c in chosen.values()})]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--jsonl", action="append", default=[],
                   help="compare_vtk.py's output; repeat to chart several runs together "
                        "(default: bench/results/vtk_compare*.jsonl)")
    p.add_argument("--all-views", action="store_true",
                   help="a pair of bars for every view (default: view 0 only, the benchmark's view)")
    p.add_argument("--out", default=os.path.join(REPO, "docs", "images", "bench_vtk_compare.png"))
    args = p.parse_args(argv)
    if not args.jsonl:
        args.jsonl = sorted(glob.glob(os.path.join(REPO, "bench", "results", "vtk_compare*.jsonl")))
    runs = []
    for path in args.jsonl:
        try:
            runs.append([json.loads(line) for line in open(path) if line.strip()])
        except (OSError, ValueError) as e:
            sys.exit("plot_vtk_compare: error: cannot read %s: %s" % (path, e))
    if not any(runs):
        sys.exit("plot_vtk_compare: error: no results (run bench/compare_vtk.py first)")
    rows, machines = latest_rows(runs, args.all_views)
    if not rows:
        sys.exit("plot_vtk_compare: error: no measured row in %s" % ", ".join(args.jsonl))
    machine = machines[0] if machines else {}
    dates = sorted({m.get("date", "?") for m in machines})
    date = dates[0] if len(dates) <= 1 else "%s to %s" % (dates[0], dates[-1])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after choosing the Agg backend

    labels = ["%s\nvs VTK %s\n%.4g mm, view %d" % (r["row"], vtk_kind(r), r["step_mm"], r["view"])
              for r in rows]
    x = list(range(len(rows)))
    width = 0.38
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(max(6.0, 1.3 * len(rows) + 2.0), 7.0),
                                      sharex=True, gridspec_kw={"height_ratios": [3, 2]})

    ours = [r.get("ours_median_ms") for r in rows]
    vtk = [r.get("vtk_median_ms") for r in rows]
    bars_ours = top.bar([i - width / 2 for i in x], [v or 0 for v in ours], width,
                        label="ours", color="#1f77b4")
    bars_vtk = top.bar([i + width / 2 for i in x], [v or 0 for v in vtk], width,
                       label="VTK 9.1", color="#ff7f0e")
    for bars, values in ((bars_ours, ours), (bars_vtk, vtk)):
        for bar, value in zip(bars, values):
            text = "not yet\nmeasured" if value is None else "%.0f" % value
            top.annotate(text, (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                         ha="center", va="bottom", fontsize=7, xytext=(0, 2),
                         textcoords="offset points")
    top.set_ylabel("median frame time, ms")
    top.set_ylim(0, 1.18 * max([v for v in ours + vtk if v is not None]))
    top.legend(loc="upper left", fontsize=8)
    top.set_title("Ours vs VTK 9.1, CT %dx%d (%s cores, %s; %s)" % (
        rows[0]["width"], rows[0]["height"], machine.get("nproc", "?"), machine.get("cpu", "?"),
        date), fontsize=9)

    ratios = [r.get("ratio") for r in rows]
    colours = ["#2ca02c" if r.get("pass") else "#d62728" if r.get("pass") is False else "#7f7f7f"
               for r in rows]
    bottom.bar(x, [v or 0 for v in ratios], 2 * width, color=colours)
    labelled = False
    for i, r in enumerate(rows):
        if r.get("target") is not None:
            bottom.hlines(r["target"], i - width, i + width, colors="black", linewidth=2.5,
                          zorder=3, label=None if labelled else "target (ours / VTK)")
            labelled = True
        text = "—" if ratios[i] is None else "%.2f" % ratios[i]
        above = max(ratios[i] or 0, r.get("target") or 0)   # clear of the target's bar
        bottom.annotate(text, (i, above), ha="center", va="bottom", fontsize=8,
                        xytext=(0, 2), textcoords="offset points")
    bottom.axhline(1.0, color="black", linewidth=0.6, linestyle=":")
    top_ratio = max([v for v in ratios if v is not None] + [r["target"] for r in rows
                                                             if r.get("target") is not None] + [1.0])
    bottom.set_ylim(0, 1.2 * top_ratio)
    bottom.set_ylabel("ours / VTK (lower is faster)")
    if any(v is None for v in ratios):
        bottom.text(0.99, 0.95, "no bar: ours not yet measured", transform=bottom.transAxes,
                    ha="right", va="top", fontsize=8, color="#7f7f7f")
    if labelled:
        bottom.legend(loc="upper left", fontsize=8)
    bottom.set_xticks(x)
    bottom.set_xticklabels(labels, fontsize=7)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print("plot_vtk_compare: wrote %s" % args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
