#include "cli.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

#include "parallel_rows.h"
#include "volume_source.h"

namespace {

// The option's text as a number; false if it is not one (CLI11 then says so itself).
bool read_number(const std::string& text, double& value) {
    char* end = nullptr;
    value = std::strtod(text.c_str(), &end);
    return end != text.c_str() && *end == '\0';
}

}  // namespace

const CLI::Validator finite_number(
    [](std::string& text) {
        double value = 0.0;
        if (read_number(text, value) && !std::isfinite(value)) return "'" + text + "' is not a finite number";
        return std::string();
    },
    "FINITE");

// (CLI11's PositiveNumber lets "nan" through, and words its error as a range up to 1.8e308.)
const CLI::Validator positive_number(
    [](std::string& text) {
        double value = 0.0;
        if (!read_number(text, value) || !std::isfinite(value) || !(value > 0.0))
            return "'" + text + "' is not a positive number";
        return std::string();
    },
    "POSITIVE");

CLI::Validator number_in(double lo, double hi) {
    const CLI::Validator range = CLI::Range(lo, hi);
    return CLI::Validator(
        [range](std::string& text) {
            double value = 0.0;
            if (read_number(text, value) && std::isnan(value)) return "'" + text + "' is not a number";
            return range(text);
        },
        range.get_description());
}

void add_common_options(CLI::App& app, CommonOptions& options, const std::string& chapter) {
    options.volume = default_volume_spec();
    options.out = chapter + ".png";
    app.add_option("--volume", options.volume,
                   "volume file (.nrrd, .nhdr, NAME_WxHxD_TYPE.raw) or built-in: sphere:N, "
                   "shepp-logan:N, marschner-lobb:N, ramp:N, box:N, aniso-sphere:N")
        ->capture_default_str();
    app.add_option("--out", options.out, "image to write: .png (8-bit) or .exr (float)")
        ->capture_default_str();
    app.add_option("--width", options.width, "image width, pixels")
        ->check(CLI::Range(1, kMaxImageSide))->capture_default_str();
    app.add_option("--height", options.height, "image height, pixels")
        ->check(CLI::Range(1, kMaxImageSide))->capture_default_str();
    app.add_option("--azimuth", options.azimuth_deg, "camera turn about +z, degrees (0 looks from +y)")
        ->check(number_in(-360.0, 360.0))->capture_default_str();
    app.add_option("--elevation", options.elevation_deg, "camera lift towards +z, degrees")
        ->check(number_in(-90.0, 90.0))->capture_default_str();
    app.add_option("--fov", options.fov_deg, "vertical field of view, degrees")
        ->check(number_in(1.0, 170.0))->capture_default_str();
    app.add_option("--distance", options.distance_scale,
                   "camera distance as a multiple of the fitting distance (< 1 moves in; "
                   "small values put the camera inside the volume)")
        ->check(number_in(0.001, 100.0))->capture_default_str();
    CLI::Option* step = app.add_option("--step", options.step_mm, "ray step, mm (default: from --quality)")
        ->check(positive_number);
    app.add_option("--quality", options.quality,
                   "without --step, the step as a share of the smallest voxel spacing: "
                   "draft 1, standard 1/2, fine 1/4")
        ->check(CLI::IsMember({"draft", "standard", "fine"}))->excludes(step)->capture_default_str();
    app.add_option("--threads", options.threads, "worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--frames", options.frames,
                   "render N timed frames after one warm-up and print one JSON line")
        ->check(CLI::Range(1, 100000));
}

int run_chapter(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
    // A bad option gets one line, like every other error (CLI11's default adds a second line).
    app.failure_message([](const CLI::App* failed, const CLI::Error& e) {
        return failed->get_name() + ": error: " + e.what() + " (--help lists the options)\n";
    });
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);   // prints help or "error: ..." and returns CLI11's exit code
    }
    try {
        return body();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), e.what());
        return 1;
    }
}

float resolve_step_mm(const CommonOptions& options, const Volume& volume) {
    const double smallest_spacing_mm = std::min({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z});
    const double share = options.quality == "draft" ? 1.0 : options.quality == "fine" ? 0.25 : 0.5;
    const double step_mm = options.step_mm > 0.0 ? options.step_mm : share * smallest_spacing_mm;
    auto g = [](const char* format, double value) {   // one number as text
        char text[32];
        std::snprintf(text, sizeof text, format, value);
        return std::string(text);
    };
    // The chapters march in float: the step must be one (checked before the conversion, which
    // would be undefined beyond float's range).
    if (!(step_mm >= double(FLT_MIN) && step_mm <= double(FLT_MAX)))
        throw std::runtime_error("--step " + g("%g", step_mm) + " mm: out of float's range (about 1e-38 to 3e38)");
    const float step_float = float(step_mm);
    // The longest ray through the box is its diagonal.
    const double diagonal_mm = glm::length(volume.bounds_max_mm() - volume.bounds_min_mm());
    if (diagonal_mm / double(step_float) > double(kMaxSamplesPerRay))
        throw std::runtime_error("--step " + g("%g", step_mm) + " mm: a ray across " + volume.name + " (diagonal " +
                                 g("%.4g", diagonal_mm) + " mm) would take " + g("%.3g", diagonal_mm / double(step_float)) +
                                 " samples, more than the " + std::to_string(kMaxSamplesPerRay) +
                                 " a ray may take; the step must be at least " +
                                 g("%.3g", diagonal_mm / double(kMaxSamplesPerRay)) + " mm");
    return step_float;
}

int resolve_threads(const CommonOptions& options) {
    return options.threads > 0 ? options.threads : default_thread_count();
}
