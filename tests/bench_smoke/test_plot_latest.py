#!/usr/bin/env python3
"""bench/plot_vtk_compare.py charts, for each row, step and view, the latest run's figures
(latest_rows): given several compare_vtk.py runs that measured the same case, the chart once
showed each of them side by side.  Checked on small runs made here, without matplotlib (the
chart's drawing is not imported by latest_rows)."""
from checklist import check, finish
import plot_vtk_compare  # noqa: E402  (bench/, put on the path by checklist)


def run(date, *summaries):
    records = [{"kind": "machine", "date": date, "nproc": 2, "cpu": "test"}]
    for row, step, view, ratio in summaries:
        records.append({"kind": "summary", "row": row, "step_mm": step, "view": view,
                        "ours_median_ms": 10.0 * ratio, "vtk_median_ms": 10.0, "ratio": ratio})
    return records


older = run("2026-12-17 21:28 UTC", ("ch06-composite", 1.0, 0, 0.40), ("ch06-composite", 1.0, 2, 0.45),
            ("ch02-mip", 1.0, 0, 0.62))
newer = run("2026-12-18 09:11 UTC", ("ch06-composite", 1.0, 0, 0.41), ("ch06-composite", 1.0, 2, 0.44))

for order, runs in (("older file first", [older, newer]), ("newer file first", [newer, older])):
    rows, machines = plot_vtk_compare.latest_rows(runs)
    keys = [(r["row"], r["step_mm"], r["view"]) for r in rows]
    check(keys == [("ch02-mip", 1.0, 0), ("ch06-composite", 1.0, 0)],
          "%s: one bar per row and step, view 0 only: %s" % (order, keys))
    check(rows[1]["ratio"] == 0.41, "%s: ch06-composite from the later run (0.41): %s" % (order, rows[1]["ratio"]))
    check(rows[0]["ratio"] == 0.62, "%s: a row only the older run measured is kept" % order)
    check(sorted(m["date"] for m in machines) == ["2026-12-17 21:28 UTC", "2026-12-18 09:11 UTC"],
          "%s: the title's dates are those of the runs charted" % order)

rows, _ = plot_vtk_compare.latest_rows([older, newer], all_views=True)
check([(r["view"], r["ratio"]) for r in rows if r["row"] == "ch06-composite"] == [(0, 0.41), (2, 0.44)],
      "--all-views: every view, each from the later run")
rows, machines = plot_vtk_compare.latest_rows([newer])
check(len(rows) == 1 and len(machines) == 1, "one run: its own rows")

finish("test_plot_latest")
