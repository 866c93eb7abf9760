// The one command line every chapter shares (docs/01_rays_and_boxes.md, "Running a chapter"):
//   chNN_name [--volume PATH|sphere:N|shepp-logan:N|marschner-lobb:N] [--out FILE.png|FILE.exr]
//             [--width W] [--height H] [--azimuth DEG] [--elevation DEG] [--fov DEG]
//             [--distance SCALE] [--step MM] [--threads N] [--frames N] [--help]
// plus each chapter's own options.
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "volume.h"

struct CommonOptions {
    std::string volume;          // file path or built-in spec; default: the CT if present
    std::string out;             // image to write (.png or .exr); default: <chapter>.png
    int width = 512;             // image width, pixels
    int height = 512;            // image height, pixels
    double azimuth_deg = 0.0;    // camera turn about +z, degrees (0: looking from +y)
    double elevation_deg = 0.0;  // camera lift towards +z, degrees
    double fov_deg = 30.0;       // vertical field of view, degrees
    double distance_scale = 1.0; // camera distance as a multiple of R / sin(fov/2); < 1 moves in
    double step_mm = 0.0;        // ray step, world units (mm); 0: from `quality`
    std::string quality = "standard";   // without --step: draft, standard or fine, a step of 1, 1/2
                                        // or 1/4 of the smallest voxel spacing (pitfalls.md 14)
    int threads = 0;             // worker threads; 0: all cores
    int frames = 0;              // > 0: time this many frames, print one JSON line
};

// Checks for numeric options.  CLI11 2.1's Range only compares, and every comparison with NaN is
// false, so "--azimuth nan" passed it (and crashed the camera); these refuse NaN as well.
extern const CLI::Validator finite_number;       // a number, not nan or +-inf
extern const CLI::Validator positive_number;     // a finite number above 0
CLI::Validator number_in(double lo, double hi);  // CLI::Range(lo, hi), and not nan

// Largest image side accepted, pixels.
constexpr int kMaxImageSide = 8192;

void add_common_options(CLI::App& app, CommonOptions& options, const std::string& chapter);

// Parses the command line and runs `body`; prints a one-line error and returns non-zero for a
// bad option, a bad input file or any other failure, so that no image is written then.
int run_chapter(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// Most samples one ray may take: the chapters number them with an int (ray_steps, ray_march.h),
// and their positions need k + 1/2 exact in float (2^23 and up are not).  A finer --step is an error, not a wrap-around.
constexpr int kMaxSamplesPerRay = 1 << 22;

// The step actually used: --step, or by --quality a whole, half (the default) or quarter of the
// smallest voxel spacing of `volume`.  Throws (naming
// --step) when it is no float number above 0, or when a ray across the volume's box would take
// more than kMaxSamplesPerRay samples.
float resolve_step_mm(const CommonOptions& options, const Volume& volume);
int resolve_threads(const CommonOptions& options);
