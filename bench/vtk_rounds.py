#!/usr/bin/env python3
"""Round by round, from the .jsonl files of bench/compare_vtk.py: for each row, step and view,
every round's median frame time of ours and of VTK, the ratio that compare_vtk.py reports (median
of the rounds' medians, ours / VTK), and the ratio of the fastest rounds (ours' fastest / VTK's
fastest).

Why: both renderers' frame times come in a fast and a slow state per process (docs/06, "Speed"),
so a run's median ratio moves with the states its rounds happened to get.  The ratio of the
fastest rounds compares the two at their best in that run; across several runs, the largest of
either is the figure to hold against a target.

    bench/vtk_rounds.py bench/results/vtk_compare_ch06_lanes_show_1mm_[c-i].jsonl
"""
import argparse
import json
import statistics
import sys


def read_runs(path):
    """(date, {(row, step_mm, view): {"ours": [ms, ...], "vtk": [ms, ...]}}) of one .jsonl file."""
    date, cases = "?", {}
    try:
        with open(path, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    d = json.loads(line)
                    if d.get("kind") == "machine":
                        date = "%s, git %s" % (d.get("date", "?"), d.get("git", "?"))
                    if d.get("kind") != "run" or "result" not in d:
                        continue
                    key = (d["row"], d["step_mm"], d["view"])
                    cases.setdefault(key, {"ours": [], "vtk": []})[d["who"]].append(float(d["result"]["median_ms"]))
                except (ValueError, KeyError, TypeError) as e:
                    raise SystemExit("vtk_rounds: %s line %d: not a compare_vtk.py result line (%s)" % (path, number, e))
    except OSError as e:
        raise SystemExit("vtk_rounds: cannot read %s: %s" % (path, e.strerror))
    if not cases:
        raise SystemExit("vtk_rounds: %s has no timed rounds (is it a compare_vtk.py .jsonl?)" % path)
    return date, cases


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("jsonl", nargs="+", help="compare_vtk.py result files (RESULTS/NAME.jsonl)")
    args = p.parse_args()
    ratios = {}   # (row, step) -> [(median ratio, fastest-rounds ratio) per case]
    for path in args.jsonl:
        date, cases = read_runs(path)
        print("%s (%s)" % (path, date))
        print("| row | step mm | view | ours ms per round | VTK ms per round | ratio (medians) | ratio (fastest rounds) |")
        print("|---|---|---|---|---|---|---|")
        for (row, step, view), times in sorted(cases.items()):
            ours, vtk = times["ours"], times["vtk"]
            if not ours or not vtk:
                print("| %s | %g | %d | %s | %s | - | - |" % (row, step, view, " ".join("%.0f" % t for t in ours) or "-",
                                                          " ".join("%.0f" % t for t in vtk) or "-"))
                continue
            median_ratio = statistics.median(ours) / statistics.median(vtk)
            fastest_ratio = min(ours) / min(vtk)
            print("| %s | %g | %d | %s | %s | %.2f | %.2f |" % (row, step, view, " ".join("%.0f" % t for t in ours),
                                                             " ".join("%.0f" % t for t in vtk), median_ratio, fastest_ratio))
            ratios.setdefault((row, step), []).append((median_ratio, fastest_ratio))
        print()
    print("Over the %d file(s), the largest of each ratio:" % len(args.jsonl))
    for (row, step), pairs in sorted(ratios.items()):
        print("  %s at %g mm (%d cases): medians %.2f, fastest rounds %.2f"
              % (row, step, len(pairs), max(m for m, _ in pairs), max(f for _, f in pairs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
