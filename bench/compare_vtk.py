#!/usr/bin/env python3
"""Side-by-side speed (and, with --accuracy, error) of this project's chapters against VTK 9.1.

For every row of the scene table below, every ray step and every view, runs our chapter binary
(`--frames N`, one JSON line) and VTK's peer script (../shared/tools/vtk_peer/render.py, one JSON
line) INTERLEAVED, A B A B ... for R rounds, then takes the median of the per-round medians of
each and the ratio ours / VTK.  The scene is the benchmark scene of
../shared/tools/vtk_peer/README.md: the CT, 512 x 512, perspective 30 degrees, anterior view.

Writes RESULTS/NAME.md (also printed) and RESULTS/NAME.jsonl (the machine, every raw JSON line,
and one summary per measured item; NAME: --name, default vtk_compare); progress goes to stderr.

Examples (from the repository root):
  /usr/bin/python3 bench/compare_vtk.py                                # the default rows, 3 x 10 frames
  /usr/bin/python3 bench/compare_vtk.py --steps 0.4785156,1.0 --views 2 --accuracy
  /usr/bin/python3 bench/compare_vtk.py --rows ch04-composite --build-dir build/cpu
  /usr/bin/python3 bench/compare_vtk.py --vtk-only                     # VTK's times alone
  python3 bench/compare_vtk.py --quick --no-vtk --rows all             # plumbing check (ctest bench-smoke)

Speed targets here are reported, never asserted: the exit status is non-zero only when a run
fails or the set-up is missing, never because a ratio misses its target.
"""
import argparse
import datetime
import glob
import json
import math
import os
import platform
import random
import shlex
import shutil
import signal
import statistics
import struct
import subprocess
import sys
import zlib

try:
    import numpy
except ImportError:  # numpy is optional: the pure-Python paths below do the same, slower
    numpy = None

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HALF_SPACING_MM = 0.4785156   # half the CT's smallest voxel spacing (0.9570312 mm)
# Above this RMSE (RGB, 0..1) the two converged images do not show the same scene: the accuracy
# table flags the row (ch02's MIP and VTK's agree to about 0.02; the renderers differ in
# interpolation details, VTK's fixed-point arithmetic and its early termination).
REFS_AGREE_RMSE = 0.05
INSTALL_HINT = "apt-get install python3-vtk9 xvfb"
VTK_RAW_IMAGE = os.path.join(REPO, "bench", "vtk_raw_image.py")
# Above this RMSE our model of VTK's display (vtk_display) does not reproduce VTK's own picture
# from its ray-cast image, and the like-for-like columns are not to be trusted (it is 0.0001).
DISPLAY_MODEL_RMSE = 0.001


# ---- the scene table ---------------------------------------------------------------------------
# name: row id for --rows; chapter: glob of the chapter folder name (chapters/NN_name);
# ours: our chapter's options for this row; vtk_mapper / vtk_mode: render.py --mapper / --mode
# (None: no VTK peer, a plumbing row); target: the speed target, ours / VTK median time.
class Row:
    def __init__(self, name, chapter, ours, vtk_mapper, vtk_mode, target, default=True):
        self.name, self.chapter, self.ours = name, chapter, list(ours)
        self.vtk_mapper, self.vtk_mode, self.target = vtk_mapper, vtk_mode, target
        self.default = default   # part of the default run (else only with --rows NAME or all)


ROWS = [
    Row("ch02-mip", "02_*", ["--ray", "max"], "cpu", "mip", 1.0),
    Row("ch04-composite", "04_*", ["--tf", "ct-bone"], "cpu", "composite", 1.5),
    Row("ch06-composite", "06_*", ["--ray", "composite", "--tf", "ct-bone"], "cpu", "composite", 0.5),
    Row("ch06-mip", "06_*", ["--ray", "max"], "cpu", "mip", 0.5),
    Row("ch07-composite", "07_*", ["--ray", "composite", "--tf", "ct-bone"], "gpu", "composite", 0.7),
    Row("ch07-mip", "07_*", ["--ray", "max"], "gpu", "mip", 0.7),
    # Not a renderer (chapter 01 only intersects boxes): tests the plumbing with --no-vtk.
    Row("ch01-plumbing", "01_*", ["--show", "length"], None, None, None, default=False),
]


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--rows", default="default",
                   help="comma-separated row names, 'default' (every row but ch01-plumbing) or "
                        "'all'; rows: " + ", ".join(r.name for r in ROWS))
    p.add_argument("--row", action="append", default=[], metavar="'NAME GLOB MAPPER MODE TARGET [OPT...]'",
                   help="add a row: chapter-folder glob, VTK mapper (cpu|gpu|none), VTK mode "
                        "(mip|composite|none), target ratio (or none), then our options; it runs whatever --rows says")
    p.add_argument("--build-dir", action="append", default=[], metavar="DIR",
                   help="where the chapter binaries are (DIR/chapters/NN_name/chNN_name); "
                        "repeat to search several, first hit wins (default: build/release)")
    p.add_argument("--volume", default=os.path.join(REPO, "data", "cranium", "cranium.nhdr"),
                   help="our --volume (default: data/cranium/cranium.nhdr)")
    p.add_argument("--vtk-volume", default=os.path.join(REPO, "build", "bench-data", "cranium.nrrd"),
                   help="VTK's --input; made by get_cranium.sh when missing "
                        "(default: build/bench-data/cranium.nrrd)")
    p.add_argument("--vtk-peer", default=os.path.join(os.path.dirname(REPO), "shared", "tools",
                                                      "vtk_peer", "render.py"),
                   help="VTK's timing script (default: REPO/../shared/tools/vtk_peer/render.py)")
    p.add_argument("--vtk-python", default="/usr/bin/python3",
                   help="interpreter that has python3-vtk9 (default: /usr/bin/python3)")
    p.add_argument("--steps", default=str(HALF_SPACING_MM),
                   help="comma-separated ray steps, mm (default: %s, half the spacing; "
                        "add 1.0 for the coarse rows)" % HALF_SPACING_MM)
    p.add_argument("--views", type=int, default=0,
                   help="extra views besides azimuth 0 elevation 0, drawn from --seed: azimuth "
                        "uniform in [-180, 180), elevation uniform in [-60, 60]")
    p.add_argument("--seed", type=int, default=1, help="seed of the extra views")
    p.add_argument("--rounds", type=int, default=3, help="interleaved rounds A B A B ... (default 3)")
    p.add_argument("--frames", type=int, default=10, help="timed frames per run (default 10)")
    p.add_argument("--width", type=int, default=512)
    p.add_argument("--height", type=int, default=512)
    p.add_argument("--threads", type=int, default=os.cpu_count() or 1,
                   help="our --threads (default: all cores, %d here); VTK keeps its default"
                        % (os.cpu_count() or 1))
    p.add_argument("--no-vtk", action="store_true", help="run only ours (no ratio)")
    p.add_argument("--vtk-only", action="store_true",
                   help="run only VTK, for every selected row, built or not")
    p.add_argument("--quick", action="store_true",
                   help="plumbing check: 1 round of 1 frame, 32 x 32, first step, no extra view")
    p.add_argument("--accuracy", action="store_true",
                   help="also render each renderer's converged image (--ref-step, ours with --ert 0 "
                        "when it has that option) and report the benchmark frame's RMSE and max "
                        "error against it (RGB, 0..1, from the 8-bit PNGs); for VTK's CPU mapper also "
                        "like for like: VTK before its display step (bench/vtk_raw_image.py) and ours "
                        "through that step (needs numpy)")
    p.add_argument("--ref-step", type=float, default=0.05, help="converged image's step, mm (0.05)")
    p.add_argument("--results", default=os.path.join(REPO, "bench", "results"),
                   help="where vtk_compare.md and .jsonl go (default: bench/results)")
    p.add_argument("--name", default="vtk_compare",
                   help="base name of the two result files (default: vtk_compare)")
    p.add_argument("--work", default=os.path.join(REPO, "build", "bench-work"),
                   help="images of the runs (default: build/bench-work)")
    p.add_argument("--require", default="",
                   help="comma-separated rows that must be measured: exit 3 when one is skipped "
                        "(the ctest bench-smoke requires ch01-plumbing)")
    p.add_argument("--timeout", type=float, default=900.0, help="seconds per run before giving up")
    args = p.parse_args(argv)
    if args.quick:
        args.rounds, args.frames, args.width, args.height, args.views = 1, 1, 32, 32, 0
        args.steps = args.steps.split(",")[0]
    if args.no_vtk and args.vtk_only:
        p.error("--no-vtk and --vtk-only exclude each other")
    if args.no_vtk and args.accuracy:
        p.error("--accuracy compares both renderers: drop --no-vtk")
    check_run_options(p, args)
    args.rows_selected = select_rows(p, args)
    return args


def check_run_options(p, args):
    """What compare_vtk.py and ab.py check alike: counts of at least 1, --views >= 0, --steps a
    list of positive mm (into args.step_list), and the default --build-dir."""
    for name in ("rounds", "frames", "width", "height", "threads"):
        if getattr(args, name) < 1:
            p.error("--%s must be at least 1" % name)
    if args.views < 0:
        p.error("--views must be >= 0")
    try:
        args.step_list = [float(s) for s in args.steps.split(",") if s.strip()]
    except ValueError:
        p.error("--steps: not a comma-separated list of numbers: %r" % args.steps)
    if not args.step_list or min(args.step_list) <= 0:
        p.error("--steps: give positive steps in mm")
    if not args.build_dir:
        args.build_dir = [os.path.join(REPO, "build", "release")]


def select_rows(p, args):
    table = list(ROWS)
    for spec in args.row:
        words = shlex.split(spec)
        if len(words) < 5:
            p.error("--row %r: give NAME GLOB MAPPER MODE TARGET [OPTIONS...]" % spec)
        name, chapter, mapper, mode, target = words[:5]
        try:
            target = None if target.lower() == "none" else float(target)
        except ValueError:
            p.error("--row %r: TARGET must be a number or none" % spec)
        mapper = None if mapper.lower() == "none" else mapper
        mode = None if mode.lower() == "none" else mode
        table.append(Row(name, chapter, words[5:], mapper, mode, target))
    if args.rows == "all":
        return table
    if args.rows == "default":
        return [r for r in table if r.default or r.name in {shlex.split(s)[0] for s in args.row}]
    by_name = {r.name: r for r in table}
    rows = []
    for name in [n.strip() for n in args.rows.split(",") if n.strip()]:
        if name not in by_name:
            p.error("--rows: unknown row %r (known: %s)" % (name, ", ".join(by_name)))
        rows.append(by_name[name])
    # A row added with --row always runs, after the ones --rows names.
    rows += [r for r in table[len(ROWS):] if r not in rows]
    return rows


def views(args):
    """View 0 is the benchmark's anterior view; then --views more from a fixed seed."""
    out = [(0.0, 0.0)]
    rng = random.Random(args.seed)
    for _ in range(args.views):
        azimuth = rng.uniform(-180.0, 180.0)
        elevation = rng.uniform(-60.0, 60.0)
        out.append((round(azimuth, 3), round(elevation, 3)))
    return out


def find_binary(build_dirs, chapter_glob):
    for build in build_dirs:
        for folder in sorted(glob.glob(os.path.join(build, "chapters", chapter_glob))):
            program = os.path.join(folder, "ch" + os.path.basename(folder))
            if os.path.isfile(program) and os.access(program, os.X_OK):
                return program
    return None


def built_time(program):
    """When the binary was linked (UTC): chapters change while they are written."""
    if not program:
        return None
    stamp = datetime.datetime.fromtimestamp(os.path.getmtime(program), datetime.timezone.utc)
    return stamp.strftime("%Y-%m-%d %H:%M UTC")


# ---- set-up checks -----------------------------------------------------------------------------
def fail(message):
    sys.exit("compare_vtk: error: " + message)


def vtk_problem(vtk_peer, vtk_python, vtk_volume, off_switch="--no-vtk"):
    """Why VTK cannot run here (a message naming what is missing and how to get it), or None.
    Makes VTK's volume with the peer's get_cranium.sh when it is missing; bench/sweep.py uses this
    too, and goes on without VTK's points."""
    if not os.path.isfile(vtk_peer):
        return ("VTK's timing script is missing: %s\n  shared/ should sit beside the repository "
                "(REPO/../shared), or pass --vtk-peer PATH; or run with %s" % (vtk_peer, off_switch))
    probe = [vtk_python, "-c", "import vtkmodules.vtkRenderingVolumeOpenGL2"]
    try:
        ok = subprocess.run(probe, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode == 0
    except OSError:
        ok = False
    if not ok:
        return ("VTK 9 is not importable by %s (python3-vtk9 not installed?)\n  install it with:  %s"
                "\n  (or run with %s)" % (vtk_python, INSTALL_HINT, off_switch))
    if not os.environ.get("DISPLAY") and not shutil.which("xvfb-run"):
        return ("xvfb-run is missing and DISPLAY is unset (Debian's VTK needs an X server)\n"
                "  install it with:  %s" % INSTALL_HINT)
    if not os.path.isfile(vtk_volume):
        getter = os.path.join(os.path.dirname(vtk_peer), "get_cranium.sh")
        folder = os.path.dirname(os.path.abspath(vtk_volume))
        print("making %s with %s" % (vtk_volume, getter), file=sys.stderr)
        if subprocess.run(["sh", getter, folder], stdout=sys.stderr).returncode != 0 \
                or not os.path.isfile(vtk_volume):
            return "could not make VTK's volume %s with %s" % (vtk_volume, getter)
    return None


def check_vtk(args):
    problem = vtk_problem(args.vtk_peer, args.vtk_python, args.vtk_volume)
    if problem:
        fail(problem)


# ---- running one side --------------------------------------------------------------------------
def run_json(cmd, timeout):
    """Runs cmd and returns the last stdout line that parses as a JSON object."""
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise RuntimeError("timed out after %.0f s: %s" % (timeout, shlex.join(cmd)))
    except OSError as e:
        raise RuntimeError("%s: %s" % (cmd[0], e))
    if proc.returncode != 0:
        tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
        raise RuntimeError("exit %d: %s\n    %s" % (proc.returncode, shlex.join(cmd), "\n    ".join(tail)))
    for line in reversed(proc.stdout.strip().splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except ValueError:
                continue
    raise RuntimeError("no JSON line in the output of: %s" % shlex.join(cmd))


def without_options(options, names):
    """options without the given ones and their values (each takes one value)."""
    out, skip = [], False
    for word in options:
        if skip:
            skip = False
        elif word in names:
            skip = True
        else:
            out.append(word)
    return out


def ours_cmd(args, program, row, step, view, frames, out, extra=()):
    azimuth, elevation = view
    # An option in extra replaces the row's own (the converged image's --ert 0 over a row's --ert).
    ours = without_options(row.ours, {word for word in extra if word.startswith("--")})
    cmd = [program, "--volume", args.volume, "--width", str(args.width), "--height", str(args.height),
           "--azimuth", repr(azimuth), "--elevation", repr(elevation), "--step", repr(step),
           "--threads", str(args.threads), "--out", out] + ours + list(extra)
    if frames:
        cmd += ["--frames", str(frames)]
    return cmd


def vtk_cmd(args, row, step, view, frames, out, warmup=None, raw_out=None):
    """VTK's peer; with raw_out, through bench/vtk_raw_image.py, which also keeps the fixed-point
    mapper's ray-cast image as it was before VTK's display resampled it (docs/06)."""
    azimuth, elevation = view
    peer = [args.vtk_peer]
    if raw_out:
        peer = [VTK_RAW_IMAGE, "--peer", args.vtk_peer, "--raw-out", raw_out]
    cmd = [args.vtk_python] + peer + ["--input", args.vtk_volume, "--mapper", row.vtk_mapper,
           "--mode", row.vtk_mode, "--sample-distance", repr(step), "--width", str(args.width),
           "--height", str(args.height), "--azimuth", repr(azimuth), "--elevation", repr(elevation),
           "--frames", str(frames)]
    if warmup is not None:
        cmd += ["--warmup", str(warmup)]
    if out:
        cmd += ["--out", out]
    return cmd


def has_option(program, option, cache={}):  # noqa: B006  (a cache of --help texts per binary)
    if program not in cache:
        proc = subprocess.run([program, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True)
        cache[program] = proc.stdout
    return (option + " ") in cache[program] or (option + "\n") in cache[program]


# ---- images and their errors -------------------------------------------------------------------
def read_png(path):
    """8- or 16-bit, non-interlaced PNG -> (width, height, channels, values 0..1 row-major)."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG" % path)
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if channels is None or depth not in (8, 16) or interlace:
        raise ValueError("%s: only 8/16-bit grey/RGB(A) non-interlaced PNGs are read" % path)
    raw = zlib.decompress(b"".join(idat))
    bpp = channels * depth // 8
    stride = width * bpp
    out = bytearray(height * stride)
    previous = bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if kind == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif kind == 2:
            for i in range(stride):
                line[i] = (line[i] + previous[i]) & 255
        elif kind == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 255
        elif kind == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = previous[i]
                c = previous[i - bpp] if i >= bpp else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        out[y * stride:(y + 1) * stride] = line
        previous = line
    if depth == 16:
        values = struct.unpack(">%dH" % (len(out) // 2), bytes(out))
        scale = 65535.0
    else:
        values, scale = out, 255.0
    if numpy is not None:
        return width, height, channels, numpy.asarray(values, dtype=numpy.float64) / scale
    return width, height, channels, [v / scale for v in values]


def rgb_error(path_a, path_b):
    """RMSE and max abs difference over the RGB channels (0..1) of two same-sized PNGs."""
    wa, ha, ca, a = read_png(path_a)
    wb, hb, cb, b = read_png(path_b)
    if (wa, ha) != (wb, hb):
        raise ValueError("%s is %dx%d, %s is %dx%d" % (path_a, wa, ha, path_b, wb, hb))
    if numpy is not None:
        a = a.reshape(ha, wa, ca)[:, :, :3]
        b = b.reshape(hb, wb, cb)[:, :, :3]
        d = numpy.abs(a - b)
        return float(numpy.sqrt((d * d).mean())), float(d.max())
    total, worst, n = 0.0, 0.0, 0
    for p in range(wa * ha):
        for c in range(min(3, ca, cb)):
            d = abs(a[p * ca + c] - b[p * cb + c])
            total += d * d
            worst = max(worst, d)
            n += 1
    return math.sqrt(total / n), worst


# ---- the machine ---------------------------------------------------------------------------------
def machine_info(argv):
    cpu = "?"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        describe = subprocess.run(["git", "-C", REPO, "describe", "--always", "--dirty", "--tags"],
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                  universal_newlines=True).stdout.strip() or "?"
    except OSError:
        describe = "?"
    return {"kind": "machine", "nproc": os.cpu_count(), "cpu": cpu, "kernel": platform.release(),
            "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "git": describe, "python": platform.python_version(),
            "loadavg_start": [round(v, 2) for v in os.getloadavg()],
            "command": shlex.join([os.path.relpath(sys.argv[0], os.getcwd())] + list(argv)),
            "cwd": os.getcwd()}


# ---- the measurement -----------------------------------------------------------------------------
def fmt(value, spec="%.1f", none="—"):
    return none if value is None else spec % value


def measure(args, emit):
    the_views = views(args)
    items = []   # (row, program, step, view index, view)
    skipped = []
    for row in args.rows_selected:
        program = find_binary(args.build_dir, row.chapter)
        if program is None and not args.vtk_only:
            why = "no binary chapters/%s/ch%s under %s (not built yet)" % (
                row.chapter, row.chapter, " or ".join(args.build_dir))
            print("compare_vtk: skip %s: %s" % (row.name, why), file=sys.stderr)
            skipped.append({"kind": "skipped", "row": row.name, "why": why})
            emit(skipped[-1])
            continue
        if row.vtk_mapper is None and args.vtk_only:
            continue
        for step in args.step_list:
            for index, view in enumerate(the_views):
                items.append((row, program, step, index, view))

    os.makedirs(args.work, exist_ok=True)
    summaries, failures = [], []
    references = {}   # (row, view) -> {"ours": png, "vtk": png}
    for n, (row, program, step, index, view) in enumerate(items, 1):
        use_ours = not args.vtk_only
        use_vtk = not args.no_vtk and row.vtk_mapper is not None
        tag = "%s_s%g_v%d" % (row.name, step, index)
        label = "[%d/%d] %s step %.4g view %d (az %g, el %g)" % (
            n, len(items), row.name, step, index, view[0], view[1])
        ours_rounds, vtk_rounds, ours_last, vtk_last = [], [], None, None
        try:
            for r in range(args.rounds):
                last = r == args.rounds - 1
                if use_ours:
                    out = os.path.join(args.work, tag + "_ours.png")
                    cmd = ours_cmd(args, program, row, step, view, args.frames, out)
                    ours_last = run_json(cmd, args.timeout)
                    ours_rounds.append(ours_last["median_ms"])
                    emit({"kind": "run", "who": "ours", "row": row.name, "step_mm": step,
                          "view": index, "azimuth": view[0], "elevation": view[1], "round": r,
                          "cmd": shlex.join(cmd), "result": ours_last})
                if use_vtk:
                    out = os.path.join(args.work, tag + "_vtk.png") if last else None
                    raw = (os.path.join(args.work, tag + "_vtkraw.png")
                           if last and keeps_raw_image(args, row) else None)
                    cmd = vtk_cmd(args, row, step, view, args.frames, out, raw_out=raw)
                    vtk_last = run_json(cmd, args.timeout)
                    vtk_rounds.append(vtk_last["median_ms"])
                    emit({"kind": "run", "who": "vtk", "row": row.name, "step_mm": step,
                          "view": index, "azimuth": view[0], "elevation": view[1], "round": r,
                          "cmd": shlex.join(cmd), "result": vtk_last})
                print("%s round %d/%d: ours %s ms, vtk %s ms" % (
                    label, r + 1, args.rounds, fmt(ours_rounds[-1] if use_ours else None, "%.0f"),
                    fmt(vtk_rounds[-1] if use_vtk else None, "%.0f")), file=sys.stderr)
        except RuntimeError as e:
            print("compare_vtk: FAILED %s: %s" % (label, e), file=sys.stderr)
            failures.append({"kind": "failed", "row": row.name, "step_mm": step, "view": index,
                             "error": str(e)})
            emit(failures[-1])
            continue

        ours_ms = statistics.median(ours_rounds) if ours_rounds else None
        vtk_ms = statistics.median(vtk_rounds) if vtk_rounds else None
        ratio = ours_ms / vtk_ms if ours_ms is not None and vtk_ms else None
        summary = {
            "kind": "summary", "row": row.name, "chapter": ours_last["chapter"] if ours_last else None,
            "program": program, "program_built": built_time(program), "step_mm": step, "view": index, "azimuth": view[0],
            "elevation": view[1], "width": args.width, "height": args.height,
            "rounds": args.rounds, "frames": args.frames,
            "ours_round_medians_ms": ours_rounds, "vtk_round_medians_ms": vtk_rounds,
            "ours_median_ms": ours_ms, "vtk_median_ms": vtk_ms, "ratio": ratio, "target": row.target,
            "pass": None if ratio is None or row.target is None else ratio <= row.target,
            "ours_threads": ours_last["threads"] if ours_last else None,
            "vtk_threads": vtk_last["threads"] if vtk_last else None,
            "vtk_mapper": vtk_last["mapper"] if vtk_last else row.vtk_mapper,
            "vtk_option": row.vtk_mapper, "vtk_mode": row.vtk_mode,
            "samples": ours_last.get("samples") if ours_last else None,
        }
        if ours_ms and summary["samples"]:
            summary["msamples_per_s_per_core"] = (summary["samples"] / (ours_ms / 1000.0)
                                                  / summary["ours_threads"] / 1e6)
        else:
            summary["msamples_per_s_per_core"] = None
        if args.accuracy and use_ours and use_vtk:
            try:
                summary.update(accuracy(args, row, program, view, index, tag, references, emit))
            except (RuntimeError, ValueError) as e:
                print("compare_vtk: accuracy FAILED %s: %s" % (label, e), file=sys.stderr)
                failures.append({"kind": "failed", "row": row.name, "step_mm": step, "view": index,
                                 "error": "accuracy: %s" % e})
                emit(failures[-1])
        print("%s: ours %s ms, vtk %s ms, ratio %s (target %s)" % (
            label, fmt(ours_ms, "%.0f"), fmt(vtk_ms, "%.0f"), fmt(ratio, "%.2f"),
            fmt(row.target, "%.2f")), file=sys.stderr)
        summaries.append(summary)
        emit(summary)
    return summaries, skipped, failures


def accuracy(args, row, program, view, index, tag, references, emit):
    """Each renderer's benchmark frame against its own converged image (same view)."""
    key = (row.name, index)
    if key not in references:
        ref_tag = "%s_v%d_ref" % (row.name, index)
        ours_ref = os.path.join(args.work, ref_tag + "_ours.png")
        vtk_ref = os.path.join(args.work, ref_tag + "_vtk.png")
        extra = ["--ert", "0"] if has_option(program, "--ert") else []
        cmd = ours_cmd(args, program, row, args.ref_step, view, 1, ours_ref, extra)
        print("compare_vtk: converged image, ours: step %g mm %s" % (args.ref_step, " ".join(extra)),
              file=sys.stderr)
        emit({"kind": "reference", "who": "ours", "row": row.name, "view": index,
              "cmd": shlex.join(cmd), "result": run_json(cmd, args.timeout)})
        vtk_ref_raw = ref_tag + "_vtkraw.png" if keeps_raw_image(args, row) else None
        cmd = vtk_cmd(args, row, args.ref_step, view, 1, vtk_ref, warmup=1,
                      raw_out=vtk_ref_raw and os.path.join(args.work, vtk_ref_raw))
        print("compare_vtk: converged image, vtk: sample distance %g mm" % args.ref_step,
              file=sys.stderr)
        emit({"kind": "reference", "who": "vtk", "row": row.name, "view": index,
              "cmd": shlex.join(cmd), "result": run_json(cmd, args.timeout)})
        references[key] = {"ours": ours_ref, "vtk": vtk_ref, "ert_off": bool(extra),
                           "vtk_raw": vtk_ref_raw and os.path.join(args.work, vtk_ref_raw)}
    ref = references[key]
    ours_rmse, ours_max = rgb_error(os.path.join(args.work, tag + "_ours.png"), ref["ours"])
    vtk_rmse, vtk_max = rgb_error(os.path.join(args.work, tag + "_vtk.png"), ref["vtk"])
    cross_rmse, cross_max = rgb_error(ref["ours"], ref["vtk"])
    if cross_rmse > REFS_AGREE_RMSE:
        print("compare_vtk: WARNING %s view %d: the two converged images differ (RMSE %.3f > %.2f): "
              "a scene mismatch or a broken reference; look at %s and %s" % (
                  row.name, index, cross_rmse, REFS_AGREE_RMSE, ref["ours"], ref["vtk"]),
              file=sys.stderr)
    out = {"ref_step_mm": args.ref_step, "ours_ref_ert_off": ref["ert_off"],
           "ours_rmse": ours_rmse, "ours_max_err": ours_max,
           "vtk_rmse": vtk_rmse, "vtk_max_err": vtk_max,
           "refs_rmse": cross_rmse, "refs_max_err": cross_max,
           "accuracy_pass": ours_rmse <= vtk_rmse}
    if ref.get("vtk_raw"):
        out.update(like_for_like(args, tag, ref))
        # Like for like: our picture against VTK's ray-cast image (neither resampled), and ours
        # through VTK's display against VTK's picture (both resampled alike).
        out["accuracy_pass_like_for_like"] = (ours_rmse <= out["vtk_raw_rmse"]
                                              and out["ours_vtk_display_rmse"] <= vtk_rmse)
    return out


def keeps_raw_image(args, row):
    """The accuracy runs of VTK's fixed-point (CPU) mapper keep its ray-cast image (numpy needed)."""
    return args.accuracy and row.vtk_mapper == "cpu" and numpy is not None


# ---- VTK's display step, and the errors like for like (docs/06) --------------------------------
def read_rgb(path):
    width, height, channels, values = read_png(path)
    return values.reshape(height, width, channels)[:, :, :3]


def display_taps(n):
    """For each of n pixels of VTK's quad, the two texels it blends and the second one's weight."""
    taps = []
    for i in range(n):
        position = (i + 0.5) * (n - 1) / n
        first = int(math.floor(position))
        taps.append((first, min(first + 1, n - 1), position - first))
    return taps


def vtk_display(image, in_use, origin):
    """What vtkOpenGLRayCastImageDisplayHelper does to a ray-cast image: its in_use[0] x in_use[1]
    texels (placed at origin on the window, counted from the bottom-left) drawn as a linearly
    filtered texture on a quad of as many pixels, texture coordinates from the first texel's centre
    to the last one's.  Pixel i of a row of n then reads the texture at i + 0.5 - (i + 0.5) / n
    texels (texel centres at whole numbers): a blend of two texels, 50/50 at the quad's edges,
    100/0 at its middle.  image: height x width x 3, top row first (as the PNGs), a numpy array or
    nested lists; returns the same kind, black outside the quad."""
    height, width = len(image), len(image[0])
    nx, ny = in_use
    x0, y0 = origin[0], height - origin[1] - ny          # the quad's top-left, top row first
    # The texture's row 0 is the quad's bottom row, but the taps are symmetric about the quad's
    # middle (pixel n - 1 - i reads n - 1 minus what pixel i reads), so top-first rows read alike.
    ytaps = display_taps(ny)
    xtaps = display_taps(nx)
    if numpy is not None and isinstance(image, numpy.ndarray):
        quad = image[y0:y0 + ny, x0:x0 + nx]
        ya, yb, fy = (numpy.array(c) for c in zip(*ytaps))
        xa, xb, fx = (numpy.array(c) for c in zip(*xtaps))
        rows = quad[ya] * (1 - fy)[:, None, None] + quad[yb] * fy[:, None, None]
        out = numpy.zeros_like(image)
        out[y0:y0 + ny, x0:x0 + nx] = (rows[:, xa] * (1 - fx)[None, :, None]
                                       + rows[:, xb] * fx[None, :, None])
        return out
    out = [[(0.0, 0.0, 0.0)] * width for _ in range(height)]
    for r, (ya, yb, fy) in enumerate(ytaps):
        first, second = image[y0 + ya], image[y0 + yb]
        blended = [tuple(u * (1 - fy) + v * fy for u, v in zip(first[x0 + x], second[x0 + x]))
                   for x in range(nx)]
        out[y0 + r][x0:x0 + nx] = [tuple(a * (1 - fx) + b * fx
                                         for a, b in zip(blended[xa], blended[xb]))
                                   for xa, xb, fx in xtaps]
    return out


def raw_image_geometry(raw_png):
    """Where VTK drew its ray-cast image: the .json bench/vtk_raw_image.py writes beside the PNG."""
    with open(os.path.splitext(raw_png)[0] + ".json") as f:
        return json.load(f)


def shown_by_vtk(image, geometry):
    """image through VTK's display step, on an 8-bit window like VTK's PNG (numpy image)."""
    return numpy.round(vtk_display(image, geometry["in_use"], geometry["origin"]) * 255.0) / 255.0


def like_for_like(args, tag, ref):
    """VTK's frame against its converged image before its display step (ray-cast images), and ours
    put through the same display step, each then against its own converged image."""
    frame_raw = os.path.join(args.work, tag + "_vtkraw.png")
    geometry = raw_image_geometry(frame_raw)
    ref_geometry = raw_image_geometry(ref["vtk_raw"])
    if (geometry["in_use"], geometry["origin"]) != (ref_geometry["in_use"], ref_geometry["origin"]):
        raise ValueError("VTK's ray-cast images of %s and its converged image sit differently: %s, %s"
                         % (tag, geometry, ref_geometry))

    def err(a, b):
        d = numpy.abs(a - b)
        return float(numpy.sqrt((d * d).mean())), float(d.max())
    vtk_frame_raw, vtk_ref_raw = read_rgb(frame_raw), read_rgb(ref["vtk_raw"])
    model = max(err(shown_by_vtk(vtk_frame_raw, geometry), read_rgb(os.path.join(args.work, tag + "_vtk.png")))[0],
                err(shown_by_vtk(vtk_ref_raw, geometry), read_rgb(ref["vtk"]))[0])
    if model > DISPLAY_MODEL_RMSE:
        print("compare_vtk: WARNING %s: the model of VTK's display misses VTK's picture by RMSE %.4f "
              "(> %g): the like-for-like columns are not to be trusted" % (tag, model, DISPLAY_MODEL_RMSE),
              file=sys.stderr)
    raw_rmse, raw_max = err(vtk_frame_raw, vtk_ref_raw)
    shown_rmse, shown_max = err(shown_by_vtk(read_rgb(os.path.join(args.work, tag + "_ours.png")), geometry),
                                shown_by_vtk(read_rgb(ref["ours"]), geometry))
    return {"vtk_raw_rmse": raw_rmse, "vtk_raw_max_err": raw_max,
            "ours_vtk_display_rmse": shown_rmse, "ours_vtk_display_max_err": shown_max,
            "vtk_display_model_rmse": model, "vtk_image_in_use": geometry["in_use"],
            "vtk_image_origin": geometry["origin"]}


# ---- the report ------------------------------------------------------------------------------------
def markdown(args, machine, summaries, skipped, failures):
    lines = ["# Ours vs VTK 9.1 on the benchmark scene", "",
             "Machine: %d cores, %s, kernel %s; %s; git %s." % (
                 machine["nproc"], machine["cpu"], machine["kernel"], machine["date"], machine["git"]),
             "Load average (1, 5, 15 min) at the start %s, at the end %s: other work on the "
             "machine slows both renderers; only the interleaved ratios compare." % (
                 machine["loadavg_start"], machine["loadavg_end"]),
             "Command: `%s`" % machine["command"], "",
             "%d interleaved rounds (ours, VTK, ours, VTK, ...) of %d frames each, %d x %d; each time "
             "is the median of the per-round medians; ratio = ours / VTK (lower is faster). "
             "Targets are the issues' goals, reported, not asserted." % (
                 args.rounds, args.frames, args.width, args.height), ""]
    head = ["row", "view", "step mm", "ours median ms", "VTK median ms", "ratio", "target",
            "pass/fail", "Msamples/s/core", "threads ours/VTK"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in summaries:
        verdict = "—" if s["pass"] is None else ("pass" if s["pass"] else "FAIL")
        lines.append("| " + " | ".join([
            s["row"], "%d (az %g, el %g)" % (s["view"], s["azimuth"], s["elevation"]),
            "%.4g" % s["step_mm"], fmt(s["ours_median_ms"]), fmt(s["vtk_median_ms"]),
            fmt(s["ratio"], "%.2f"), fmt(s["target"], "≤ %.1f"), verdict,
            fmt(s["msamples_per_s_per_core"], "%.1f"),
            "%s/%s" % (fmt(s["ours_threads"], "%d"), fmt(s["vtk_threads"], "%d"))]) + " |")
    for s in skipped:
        lines.append("| %s | — | — | not built | — | — | — | skipped | — | — |" % s["row"])
    for f in failures:
        lines.append("| %s | %d | %.4g | run failed | — | — | — | error | — | — |" % (
            f["row"], f["view"], f["step_mm"]))
    if any("ours_rmse" in s for s in summaries):
        lines += ["", "## Accuracy: each renderer's benchmark frame against its own converged image", "",
                  "Converged image: step %g mm (ours also with `--ert 0` where the chapter has it; VTK "
                  "keeps its early termination). Errors over RGB in 0..1 from the 8-bit PNGs (so "
                  "1/255 = 0.0039 is one grey level). Issue 5: ours should be no worse than VTK's."
                  % args.ref_step, "",
                  "VTK draws its ray-cast image on the window as a linearly filtered texture whose N "
                  "texel centres are spread over N pixels, a blend of two texels that is 50/50 at "
                  "the image's edges (docs/06): a blur, which lowers a coarse frame's error. So two "
                  "more columns compare like with like, for VTK's CPU mapper: VTK's ray-cast images "
                  "before that display step (`bench/vtk_raw_image.py`) against our pictures, and our "
                  "pictures put through the same display step against VTK's. \"model\": how far "
                  "that display step, applied to VTK's ray-cast images, is from VTK's own pictures.", "",
                  "| row | view | step mm | ours RMSE | ours max | VTK RMSE | VTK max | ours ≤ VTK | "
                  "VTK RMSE before its display | ours RMSE through VTK's display | like for like: "
                  "ours ≤ VTK | model | ours ref vs VTK ref RMSE |", "|" + "---|" * 13]
        for s in summaries:
            if "ours_rmse" not in s:
                continue
            if "vtk_raw_rmse" in s:
                like = "%.4f | %.4f | %s | %.4f" % (
                    s["vtk_raw_rmse"], s["ours_vtk_display_rmse"],
                    "yes" if s["accuracy_pass_like_for_like"] else "NO", s["vtk_display_model_rmse"])
            else:
                like = "— | — | — | —"
            lines.append("| %s | %d | %.4g | %.4f | %.3f | %.4f | %.3f | %s | %s | %.4f%s |" % (
                s["row"], s["view"], s["step_mm"], s["ours_rmse"], s["ours_max_err"], s["vtk_rmse"],
                s["vtk_max_err"], "yes" if s["accuracy_pass"] else "NO", like, s["refs_rmse"],
                " (differ: check the scene)" if s["refs_rmse"] > REFS_AGREE_RMSE else ""))
    if failures:
        lines += ["", "Failures:"] + ["- %s view %d step %g: %s" % (
            f["row"], f["view"], f["step_mm"], f["error"].replace("\n", " ")) for f in failures]
    return "\n".join(lines) + "\n"


def main(argv):
    # SIGTERM unwinds like Ctrl-C, so subprocess.run kills the run in flight instead of leaving it.
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    args = parse_args(argv)
    if not args.vtk_only and not os.path.isfile(args.volume) and ":" not in args.volume:
        fail("our volume %s is missing: run  sh data/get_cranium.sh  (or pass --volume)" % args.volume)
    if not args.no_vtk:
        check_vtk(args)
    os.makedirs(args.results, exist_ok=True)
    machine = machine_info(argv)
    jsonl_path = os.path.join(args.results, args.name + ".jsonl")
    md_path = os.path.join(args.results, args.name + ".md")
    with open(jsonl_path + ".tmp", "w") as jsonl:
        def emit(obj):
            jsonl.write(json.dumps(obj) + "\n")
            jsonl.flush()
        emit(machine)
        summaries, skipped, failures = measure(args, emit)
        machine["loadavg_end"] = [round(v, 2) for v in os.getloadavg()]
        emit({"kind": "machine_end", "loadavg_end": machine["loadavg_end"]})
    if not summaries and not failures:
        # Nothing ran (no selected row is built: a wrong --build-dir, say): the results of the
        # last run stay as they were, rather than being replaced by a table of "not built".
        os.remove(jsonl_path + ".tmp")
        print("compare_vtk: error: nothing was measured (no selected row is built); %s and %s "
              "left as they were" % (md_path, jsonl_path), file=sys.stderr)
        return 2
    os.replace(jsonl_path + ".tmp", jsonl_path)
    text = markdown(args, machine, summaries, skipped, failures)
    with open(md_path, "w") as f:
        f.write(text)
    print(text)
    print("compare_vtk: wrote %s and %s" % (md_path, jsonl_path), file=sys.stderr)
    if failures:
        return 1
    measured = {s["row"] for s in summaries}
    missing = [r for r in args.require.split(",") if r.strip() and r.strip() not in measured]
    if missing:
        print("compare_vtk: error: required rows not measured: %s" % ", ".join(missing),
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
