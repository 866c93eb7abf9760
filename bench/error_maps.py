#!/usr/bin/env python3
"""Where each renderer's error is: its benchmark frame and its difference from its own converged image.

  /usr/bin/python3 bench/error_maps.py --row ch06-composite --step 1 --view 2 \\
      [--work build/bench-work] [--gain 8] [--crop X0,Y0,X1,Y1] [--like-for-like]
      [--out docs/images/error_maps_ch06_s1_v2.png]

Reads the images that `bench/compare_vtk.py --accuracy` leaves in --work (ROW_sSTEP_vVIEW_ours.png,
ROW_vVIEW_ref_ours.png and the same for vtk) and draws, for ours and for VTK, the frame beside
|frame - converged| (the largest of R, G, B, times --gain, so that 1/--gain is white).  The RMSE
printed in each title is compare_vtk's (RGB, 0..1, 8-bit PNGs).  With --crop, two more panels per
renderer show that box of pixels (x from X0 up to X1, y from Y0 up to Y1, y down from the top) enlarged:
the frame, brighter by --crop-gain, and its error, and the title says what share of the renderer's
squared error lies inside the box.  With --like-for-like, two more rows: VTK's ray-cast image before
VTK's display step resamples it (compare_vtk keeps it as ROW_..._vtkraw.png), and ours put through
that display step (compare_vtk.vtk_display; docs/06).  Run compare_vtk first.
"""
import argparse
import os
import sys

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_vtk  # noqa: E402  (PNG reading, the error measure)

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the Agg backend)

REPO = compare_vtk.REPO


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--row", required=True, help="a compare_vtk row, e.g. ch06-composite")
    p.add_argument("--step", required=True, help="the step as compare_vtk names it (1, 0.478516)")
    p.add_argument("--view", type=int, default=0)
    p.add_argument("--work", default=os.path.join(REPO, "build", "bench-work"))
    p.add_argument("--gain", type=float, default=8.0, help="error scale: an error of 1/GAIN is white (8)")
    p.add_argument("--crop", default=None, help="X0,Y0,X1,Y1: also show this box of pixels enlarged")
    p.add_argument("--crop-gain", type=float, default=3.0, help="brightness of the enlarged frame (3)")
    p.add_argument("--like-for-like", action="store_true",
                   help="two more rows: VTK's ray-cast image before its display step and ours through that "
                        "step (compare_vtk's like-for-like columns; needs its ROW_..._vtkraw.png images)")
    p.add_argument("--out", default=None, help="PNG to write (default docs/images/error_maps_ROW_sSTEP_vVIEW.png)")
    args = p.parse_args(argv)
    out = args.out or os.path.join(REPO, "docs", "images", "error_maps_%s_s%s_v%d.png" % (args.row, args.step, args.view))
    crop = None
    if args.crop:
        try:
            crop = [int(v) for v in args.crop.split(",")]
        except ValueError:
            crop = []
        if len(crop) != 4 or crop[0] < 0 or crop[1] < 0 or crop[2] <= crop[0] or crop[3] <= crop[1]:
            sys.exit("error_maps.py: --crop %s: give X0,Y0,X1,Y1 in pixels with 0 <= X0 < X1 and 0 <= Y0 < Y1"
                     % args.crop)
    def image_pair(who):
        frame = os.path.join(args.work, "%s_s%s_v%d_%s.png" % (args.row, args.step, args.view, who))
        ref = os.path.join(args.work, "%s_v%d_ref_%s.png" % (args.row, args.view, who))
        for path in (frame, ref):
            if not os.path.exists(path):
                sys.exit("error_maps.py: %s is missing: run bench/compare_vtk.py --accuracy with this row, "
                         "step and view first" % path)
        return frame, compare_vtk.read_rgb(frame), compare_vtk.read_rgb(ref)

    pairs = []   # (title, frame, converged)
    for who, name in (("ours", "ours"), ("vtk", "VTK 9.1")):
        _, a, b = image_pair(who)
        pairs.append((name, a, b))
    if args.like_for_like:
        # compare_vtk's like-for-like columns: VTK before its display step, ours through it.
        frame_raw, a, b = image_pair("vtkraw")
        geometry = compare_vtk.raw_image_geometry(frame_raw)
        pairs.append(("VTK 9.1 before its display step", a, b))
        pairs.append(("ours through VTK's display step",
                      compare_vtk.shown_by_vtk(pairs[0][1], geometry), compare_vtk.shown_by_vtk(pairs[0][2], geometry)))
    panels = []
    for name, a, b in pairs:
        rmse = float(numpy.sqrt(((a - b) ** 2).mean()))
        worst = float(numpy.abs(a - b).max())
        if crop and (crop[2] > a.shape[1] or crop[3] > a.shape[0]):
            sys.exit("error_maps.py: --crop %s reaches outside the %d x %d frames" % (args.crop, a.shape[1], a.shape[0]))
        squared = ((a - b) ** 2).sum(axis=2)
        share = squared[crop[1]:crop[3], crop[0]:crop[2]].sum() / max(squared.sum(), 1e-30) if crop else None
        panels.append((name, a, numpy.clip(numpy.abs(a - b).max(axis=2) * args.gain, 0.0, 1.0), rmse, worst, share))
    columns = 4 if crop else 2
    figure, axes = plt.subplots(len(panels), columns, figsize=(4.5 * columns, 4.5 * len(panels)))
    for row, (name, frame, error, rmse, worst, share) in enumerate(panels):
        axes[row][0].imshow(frame)
        axes[row][0].set_title("%s: step %s mm, view %d" % (name, args.step, args.view))
        axes[row][1].imshow(error, cmap="gray", vmin=0.0, vmax=1.0)
        axes[row][1].set_title("|frame - own converged| x %g\nRMSE %.4f, max %.3f" % (args.gain, rmse, worst))
        if crop:
            x0, y0, x1, y1 = crop
            for axis in axes[row][:2]:
                axis.add_patch(matplotlib.patches.Rectangle((x0 - 0.5, y0 - 0.5), x1 - x0, y1 - y0,
                                                            fill=False, edgecolor="cyan", linewidth=1))
            axes[row][2].imshow(numpy.clip(frame[y0:y1, x0:x1] * args.crop_gain, 0.0, 1.0), interpolation="nearest")
            axes[row][2].set_title("the box, frame x %g" % args.crop_gain)
            axes[row][3].imshow(error[y0:y1, x0:x1], cmap="gray", vmin=0.0, vmax=1.0, interpolation="nearest")
            axes[row][3].set_title("the box, error x %g\n%.0f %% of the squared error" % (args.gain, 100.0 * share))
        for axis in axes[row]:
            axis.set_xticks([])
            axis.set_yticks([])
    figure.suptitle("%s: where the error is (white: %.3f or more)" % (args.row, 1.0 / args.gain))
    figure.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - 0.03 * 2 / len(panels)))   # room for the title above
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    figure.savefig(out, dpi=80)
    print("error_maps.py: wrote %s (RMSE: %s)" % (out, ", ".join("%s %.4f" % (p[0], p[3]) for p in panels)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
