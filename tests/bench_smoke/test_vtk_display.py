#!/usr/bin/env python3
"""bench/compare_vtk.py's model of VTK's display step (vtk_display; docs/06, "What VTK's display
does to its picture"), checked without VTK: by hand on tiny images, and against a picture VTK 9.1
made.  Pure Python (numpy is not needed; where it is there, its path must agree).

The fixture in data/ was made once with VTK 9.1 (python3-vtk9), from the repository root:
  /usr/bin/python3 bench/vtk_raw_image.py --peer ../shared/tools/vtk_peer/render.py \\
      --raw-out tests/bench_smoke/data/vtk_display_raw.png --input build/bench-data/cranium.nrrd \\
      --mode composite --sample-distance 1.0 --width 96 --height 80 --azimuth 30 --elevation 20 \\
      --frames 1 --warmup 1 --out tests/bench_smoke/data/vtk_display_vtk.png
vtk_display_raw.png is VTK's ray-cast image before its display step (75 x 60 texels at (8, 5) on the
96 x 80 window, in vtk_display_raw.json), vtk_display_vtk.png the picture VTK showed.
"""
import json
import math
import os

from checklist import HERE, check, finish
import compare_vtk  # noqa: E402  (bench/, put on the path by checklist)


def rows_of(path):
    """A PNG as top-first rows of (r, g, b) tuples in 0..1."""
    width, height, channels, values = compare_vtk.read_png(path)
    values = list(values)
    return [[tuple(values[(y * width + x) * channels:(y * width + x) * channels + 3])
             for x in range(width)] for y in range(height)]


def rmse_and_max(a, b):
    total, worst, n = 0.0, 0.0, 0
    for row_a, row_b in zip(a, b):
        for pa, pb in zip(row_a, row_b):
            for u, v in zip(pa, pb):
                d = abs(u - v)
                total, worst, n = total + d * d, max(worst, d), n + 1
    return math.sqrt(total / n), worst


def as_8_bit(image):
    return [[tuple(round(v * 255.0) / 255.0 for v in p) for p in row] for row in image]


# 1. The taps by hand: 5 texels over 5 pixels, texel centres 0..4 spread over pixel centres,
#    so pixel i reads (i + 0.5) * 4 / 5 = 0.4, 1.2, 2.0, 2.8, 3.6.
taps = compare_vtk.display_taps(5)
expected = [(0, 1, 0.4), (1, 2, 0.2), (2, 3, 0.0), (2, 3, 0.8), (3, 4, 0.6)]
check(all(a == c and b == d and abs(f - g) < 1e-12 for (a, b, f), (c, d, g) in zip(taps, expected)),
      "5 texels on 5 pixels read at 0.4, 1.2, 2.0, 2.8, 3.6: %s" % taps)
wide = compare_vtk.display_taps(400)
check(abs(wide[0][2] - 0.49875) < 1e-12 and abs(wide[-1][2] - 0.50125) < 1e-12 and wide[-1][:2] == (398, 399),
      "400 texels: the edge pixels blend their two texels about 50/50 (%.5f, %.5f)"
      % (wide[0][2], wide[-1][2]))

# 2. A 3 x 2 quad at (1, 1), counted from the bottom-left, on a 5 x 5 window: top-first rows 2
#    and 3.  Columns read 1/3, 1, 5/3; rows (bottom first) read 1/4, 3/4.
bottom, top = [1.0, 2.0, 4.0], [8.0, 16.0, 32.0]
black = (0.0,) * 3
window = [[black] * 5 for _ in range(5)]
window[2] = [black] + [(v,) * 3 for v in top] + [black]       # top-first row 2 = the quad's top
window[3] = [black] + [(v,) * 3 for v in bottom] + [black]    # top-first row 3 = the quad's bottom
shown = compare_vtk.vtk_display(window, (3, 2), (1, 1))


def lerp(a, b, f):
    return a * (1 - f) + b * f


def at(f_row, x):
    first, second, f = [(0, 1, 1 / 3), (1, 2, 0.0), (1, 2, 2 / 3)][x]
    return lerp(lerp(bottom[first], bottom[second], f), lerp(top[first], top[second], f), f_row)


want = [[at(0.75, x) for x in range(3)], [at(0.25, x) for x in range(3)]]
got = [[shown[2 + r][1 + x][0] for x in range(3)] for r in range(2)]
check(all(abs(g - w) < 1e-12 for gr, wr in zip(got, want) for g, w in zip(gr, wr)),
      "a 3 x 2 quad: the top picture row reads 3/4 of the way up the texture, the bottom 1/4 "
      "(got %s, want %s)" % (got, want))
check(all(shown[y][x] == black for y in range(5) for x in range(5)
          if not (2 <= y <= 3 and 1 <= x <= 3)), "outside the quad the window stays black")
flat = [[(0.25, 0.5, 0.75)] * 7 for _ in range(6)]
check(all(abs(v - w) < 1e-12 for row in compare_vtk.vtk_display(flat, (7, 6), (0, 0))
          for p in row for v, w in zip(p, (0.25, 0.5, 0.75))), "a flat image stays flat")

# 3. Against VTK: the model applied to VTK's ray-cast image gives VTK's picture (to one 8-bit
#    level), and taking the ray-cast image as the picture (no display step) does not.
data = os.path.join(HERE, "data")
geometry = json.load(open(os.path.join(data, "vtk_display_raw.json")))
raw = rows_of(os.path.join(data, "vtk_display_raw.png"))
vtk_picture = rows_of(os.path.join(data, "vtk_display_vtk.png"))
model = as_8_bit(compare_vtk.vtk_display(raw, geometry["in_use"], geometry["origin"]))
rmse, worst = rmse_and_max(model, vtk_picture)
check(rmse < compare_vtk.DISPLAY_MODEL_RMSE and worst <= 1.5 / 255,
      "VTK's ray-cast image through the model is VTK's picture: RMSE %.5f (< %g), max %.4f (<= 1.5/255)"
      % (rmse, compare_vtk.DISPLAY_MODEL_RMSE, worst))
rmse_plain, _ = rmse_and_max(as_8_bit(raw), vtk_picture)
check(rmse_plain > 10 * compare_vtk.DISPLAY_MODEL_RMSE,
      "without the display step the ray-cast image is not VTK's picture: RMSE %.4f" % rmse_plain)

# 4. numpy's path, where numpy is there, is the pure-Python one.
if compare_vtk.numpy is not None:
    np = compare_vtk.numpy
    fast = compare_vtk.vtk_display(np.array(raw), geometry["in_use"], geometry["origin"])
    slow = np.array(compare_vtk.vtk_display(raw, geometry["in_use"], geometry["origin"]))
    check(float(np.abs(fast - slow).max()) < 1e-12, "numpy's path gives the pure-Python path's image")
else:
    print("note: numpy is not installed here: its path is not compared")

finish("test_vtk_display")
