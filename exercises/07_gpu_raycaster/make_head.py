#!/usr/bin/env python3
"""A small int16 CT-like head for exercise 07.front_to_back (exercises.cmake), made at build time.

    python3 exercises/07_gpu_raycaster/make_head.py OUT.nrrd

40 x 40 x 28 voxels, spacing 1 x 1 x 1.5 mm (anisotropic, like the CT), values in Hounsfield
units: air -1000, soft tissue 40, a skull shell from 400 to 1400 HU with two eye sockets cut out
of its front (+y), brain 30.  int16, so the GPU reads
it as GL_R16 and the shader must map texels back to HU (value_scale, value_offset): a float
phantom, where that map is the identity, would not notice a loop that forgets it.
"""
import math
import struct
import sys

DIMS = (40, 40, 28)
SPACING_MM = (1.0, 1.0, 1.5)


def hounsfield(x_mm, y_mm, z_mm):
    """The value at a point, mm from the centre of the box."""
    # The head: an ellipsoid of radii 17, 18, 18 mm; r = 1 on its surface.
    r = math.sqrt((x_mm / 17.0) ** 2 + (y_mm / 18.0) ** 2 + (z_mm / 18.0) ** 2)
    if r > 1.0:
        return -1000
    if 0.75 <= r <= 0.9:       # the skull, minus the eye sockets
        for side in (-1.0, 1.0):
            if math.dist((x_mm, y_mm, z_mm), (side * 6.5, 14.0, 2.0)) < 4.0:
                return 40
        return int(round(900.0 + 500.0 * math.sin(0.35 * x_mm + 0.2 * z_mm) * math.cos(0.3 * y_mm)))
    return 30 if r < 0.75 else 40


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_head.py OUT.nrrd")
    nx, ny, nz = DIMS
    centre = [0.5 * (n - 1) * s for n, s in zip(DIMS, SPACING_MM)]
    voxels = bytearray()
    for k in range(nz):                 # x fastest, as the NRRD stores it
        for j in range(ny):
            for i in range(nx):
                p = [n * s - c for n, s, c in zip((i, j, k), SPACING_MM, centre)]
                voxels += struct.pack("<h", hounsfield(*p))
    header = ("NRRD0004\n# made by exercises/07_gpu_raycaster/make_head.py\n"
              "type: int16\ndimension: 3\nsizes: %d %d %d\nspacings: %g %g %g\n"
              "kinds: domain domain domain\nendian: little\nencoding: raw\n\n"
              % (DIMS + SPACING_MM))
    with open(sys.argv[1], "wb") as f:
        f.write(header.encode("ascii") + bytes(voxels))


if __name__ == "__main__":
    main()
