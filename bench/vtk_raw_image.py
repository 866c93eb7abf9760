#!/usr/bin/python3
"""Runs VTK's peer script unchanged and also keeps VTK's ray-cast image as the ray caster made it,
before VTK's display step resamples it onto the window.

Why (docs/06, "What VTK's display does to its picture"): vtkFixedPointVolumeRayCastMapper casts one
ray per pixel of the volume's screen rectangle (N x M pixels), then draws that image as a
texture on a quad of the same N x M pixels, with linear filtering and texture coordinates from
the first texel's centre to the last one's.  So N texel centres are spread over N pixel centres:
pixel i reads the texture at i + 0.5 - (i + 0.5) / N texels, a blend of two texels that is 50/50
at the rectangle's edges and 100/0 at its middle.  That blend is a blur, and a blur lowers the
error of a coarse frame against a converged one.  This script lets compare_vtk.py measure VTK's
error with and without it, and put our images through the same display.

Usage (Debian's interpreter, which has python3-vtk9):
  /usr/bin/python3 bench/vtk_raw_image.py --peer ../shared/tools/vtk_peer/render.py \\
      --raw-out raw.png  PEER-OPTIONS...

Writes raw.png (16-bit RGB, the window's size, the ray-cast image placed where VTK draws it,
black elsewhere, top row first like the peer's --out) and raw.json (the image's origin and size on
the window, from vtkFixedPointRayCastImage).  Everything else, the JSON line included, is the peer's.
"""
import json
import os
import runpy
import struct
import sys
import zlib


def split_argv(argv):
    """(--peer path, --raw-out path, the peer's own options)."""
    peer, raw_out, rest = None, None, []
    words = iter(argv)
    for word in words:
        if word in ("--peer", "--raw-out"):
            value = next(words, None)
            if value is None:
                sys.exit("vtk_raw_image: %s needs a value" % word)
            if word == "--peer":
                peer = value
            else:
                raw_out = value
        else:
            rest.append(word)
    if not peer or not raw_out:
        sys.exit("vtk_raw_image: give --peer PATH and --raw-out PATH (then the peer's options)")
    if not os.path.isfile(peer):
        sys.exit("vtk_raw_image: the peer script %s is missing" % peer)
    if not raw_out.endswith(".png"):
        sys.exit("vtk_raw_image: --raw-out must name a .png file, not %s" % raw_out)
    return peer, raw_out, rest


def write_png16(path, width, height, rows):
    """rows: height lists of width * 3 ints in 0..65535, top row first."""
    body = b"".join(b"\x00" + struct.pack(">%dH" % (width * 3), *row) for row in rows)
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 16, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(body, 6)))
        f.write(chunk(b"IEND", b""))


def main():
    peer, raw_out, rest = split_argv(sys.argv[1:])
    if not os.environ.get("DISPLAY") and "--no-xvfb" not in rest:
        # The peer would re-run itself under xvfb-run and leave this wrapper behind: do it here.
        xvfb = ["xvfb-run", "-a", "-s", "-screen 0 1024x1024x24"]
        os.execvp(xvfb[0], xvfb + [sys.executable, os.path.abspath(__file__)] + sys.argv[1:])

    # Keep every fixed-point mapper the peer makes (it makes one), so its image outlives main().
    import vtkmodules.vtkRenderingVolume as volume_module
    real_mapper = volume_module.vtkFixedPointVolumeRayCastMapper
    made = []

    def recording_mapper():
        mapper = real_mapper()
        made.append(mapper)
        return mapper
    volume_module.vtkFixedPointVolumeRayCastMapper = recording_mapper

    sys.argv = [peer] + rest
    runpy.run_path(peer, run_name="__main__")   # the peer, unchanged: renders, times, prints
    if len(made) != 1:
        sys.exit("vtk_raw_image: the peer made %d fixed-point mappers (use --mapper cpu)" % len(made))

    image = made[0].GetRayCastImage()
    in_use = list(image.GetImageInUseSize())
    origin = list(image.GetImageOrigin())
    memory = list(image.GetImageMemorySize())
    viewport = list(image.GetImageViewportSize())
    if min(in_use) < 1 or origin[0] + in_use[0] > viewport[0] or origin[1] + in_use[1] > viewport[1]:
        sys.exit("vtk_raw_image: VTK's ray-cast image %s at %s does not fit its %s viewport"
                 % (in_use, origin, viewport))
    # GetImage() comes back as a SWIG-style pointer string "_<hex address>_p_void": read the
    # memory[0] x memory[1] RGBA unsigned shorts (15-bit fixed point, 32767 = 1.0) behind it.
    import ctypes
    pointer = image.GetImage()
    try:
        address = int(pointer.split("_")[1], 16)
    except (AttributeError, IndexError, ValueError):
        sys.exit("vtk_raw_image: cannot read VTK's ray-cast image pointer %r" % (pointer,))
    texels = (ctypes.c_uint16 * (memory[0] * memory[1] * 4)).from_address(address)

    width, height = viewport
    rows = []
    for y in range(height - 1, -1, -1):     # the texture's row 0 is the window's bottom row
        row = [0] * (width * 3)
        ty = y - origin[1]
        if 0 <= ty < in_use[1]:
            for tx in range(in_use[0]):
                base = (ty * memory[0] + tx) * 4
                x = origin[0] + tx
                # 15-bit fixed point (32767 = 1.0) -> 16-bit PNG (65535 = 1.0)
                row[3 * x:3 * x + 3] = [min(65535, round(v * 65535 / 32767))
                                        for v in texels[base:base + 3]]
        rows.append(row)
    write_png16(raw_out, width, height, rows)
    with open(os.path.splitext(raw_out)[0] + ".json", "w") as f:
        json.dump({"in_use": in_use, "origin": origin, "viewport": viewport, "memory": memory,
                   "rows_bottom_up": True}, f)
        f.write("\n")


if __name__ == "__main__":
    main()
