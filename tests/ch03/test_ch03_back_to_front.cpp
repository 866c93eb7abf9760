// Chapter 03 (docs/03_back_to_front.md): emission-absorption, back to front, against the exact
// solution for piecewise-constant media (tests/support/ground_truth.h,
// ../shared/reference/accuracy.md sections 3-4).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera.h"
#include "chapter_process.h"
#include "ground_truth.h"
#include "phantoms.h"
#include "ray_march.h"
#include "transfer_function.h"

namespace {

const std::string kProgram = CH03_PROGRAM;
constexpr double kPhantomBoxMm = 200.0;   // built-in phantoms fill [0, 200]^3 mm

std::string write_text(const std::string& name, const std::string& text) {
    const std::string path = test_output_path(name);
    std::ofstream(path) << text;
    return path;
}

std::vector<std::string> view_args(int size, double azimuth, double elevation) {
    return {"--width", std::to_string(size), "--height", std::to_string(size), "--azimuth",
            std::to_string(azimuth), "--elevation", std::to_string(elevation)};
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// The ray's interval inside an axis-aligned box, in double (t >= 0); false for a miss.
bool box_interval(const Ray& ray, glm::dvec3 lo, glm::dvec3 hi, double& t0, double& t1) {
    t0 = 0.0;
    t1 = INFINITY;
    for (int a = 0; a < 3; ++a) {
        const double inv = 1.0 / ray.direction[a];
        double ta = (lo[a] - ray.origin[a]) * inv, tb = (hi[a] - ray.origin[a]) * inv;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 < t1;
}

// The colour (r, g, b) and opacity per mm used by the constant-medium tests.
constexpr double kAlpha = 0.05;                  // per mm
const glm::dvec3 kColour(0.9, 0.6, 0.3);
const double kTau = -std::log(1.0 - kAlpha);     // extinction per mm (accuracy.md section 4)

double max_channel_error(const glm::vec4& a, const EmissionAbsorption& b) {
    return std::max({std::abs(a.r - b.colour.r), std::abs(a.g - b.colour.g), std::abs(a.b - b.colour.b),
                     std::abs(a.a - b.alpha)});
}

}  // namespace

// ---- a uniform medium: exact for any step ------------------------------------------------------
// A transfer function constant over every value makes the whole volume box a uniform medium, so
// along each ray C = c (1 - e^{-tau L}) exactly (Max's constant-coefficient solution).  With
// opacity correction the steps' transmittances multiply to (1 - alpha)^{L / 1 mm} whatever the
// step, the residual step included, so the image matches to float rounding.
TEST(Ch03Composite, UniformMediumMatchesTheClosedFormForAnyStep) {
    const std::string tf = write_text("uniform.tf", "unit_distance_mm 1\nopacity 0 0.05\ncolour 0 0.9 0.6 0.3\n");
    const int size = 48;
    const Camera camera = orbit_camera(glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), 30.0, 20.0, 30.0, size, size);
    const Volume volume = make_builtin_volume("box:17");
    for (const char* step : {"0.7", "1.3", "3.7"}) {
        const Image image = render_exr(kProgram, with(view_args(size, 30, 20), {"--volume", "box:17", "--tf", tf,
                                                                                 "--step", step}), "uniform");
        const Image uncorrected = render_exr(kProgram, with(view_args(size, 30, 20), {"--volume", "box:17", "--tf", tf,
                                             "--step", step, "--no-opacity-correction"}), "uniform_nc");
        double worst = 0.0, worst_uncorrected = 0.0, worst_naive_residual = 0.0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const VoxelRay ray = voxel_ray(volume, camera.ray_through_pixel(x, y));
                if (!ray.hit) continue;
                const double length = ray.length_mm;
                const EmissionAbsorption exact = exact_emission_absorption(
                    {{0.0, length, 0.0}}, [](double) { return kTau; }, [](double) { return kColour; });
                worst = std::max(worst, max_channel_error(image.at(x, y), exact));
                worst_uncorrected = std::max(worst_uncorrected, max_channel_error(uncorrected.at(x, y), exact));
                // What a renderer gets that gives the residual step a full step's opacity.
                const RaySteps steps = ray_steps(ray.length_mm, std::stof(step));
                const int n = steps.full_steps + (steps.residual_mm > 0.0f);
                const double naive_alpha = 1.0 - std::pow(1.0 - kAlpha, n * std::stod(step));
                worst_naive_residual = std::max(worst_naive_residual, std::abs(naive_alpha - exact.alpha));
            }
        std::printf("step %s mm: max error %.2g; uncorrected %.3f; residual as a full step %.3f\n", step, worst,
                    worst_uncorrected, worst_naive_residual);
        EXPECT_LT(worst, 2e-5) << step;   // ~n u for the n products along the ray (accuracy.md section 6)
        EXPECT_GT(worst_uncorrected, 0.05) << step;
        EXPECT_GT(worst_naive_residual, 0.005) << step;
    }
    std::filesystem::remove(tf);
}

// ---- a box: piecewise constant, exact up to the step ----------------------------------------
// box:65 with nearest reconstruction is exactly the indicator of an axis-aligned box (each
// voxel valued 1 reaching half a voxel beyond its centre), and a transfer function that is 0
// at value 0 and constant at value 1 makes it a box of uniform medium in empty space.  The
// midpoint of each step decides whether the whole step counts, so each of the two boundaries
// moves by at most half a step: |C - C_exact| <= c tau h (the derivative of 1 - e^{-tau L} is at
// most tau).
TEST(Ch03Composite, BoxOfMediumMatchesExactEmissionAbsorptionUpToTheStep) {
    const std::string tf = write_text("box.tf", "unit_distance_mm 1\nopacity 0 0\nopacity 0.49 0\nopacity 0.51 0.05\n"
                                                "colour 0 0.9 0.6 0.3\n");
    const int size = 48;
    const Camera camera = orbit_camera(glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), 30.0, 20.0, 30.0, size, size);
    const Volume volume = make_builtin_volume("box:65");
    int i_lo = -1, i_hi = -1;
    for (int i = 0; i < volume.dims.x; ++i)
        if (volume.value(i, 32, 32) == 1.0f) { if (i_lo < 0) i_lo = i; i_hi = i; }
    const double spacing = volume.spacing_mm.x;
    const glm::dvec3 lo((i_lo - 0.5) * spacing), hi((i_hi + 0.5) * spacing);
    for (double step : {2.0, 1.0, 0.5}) {
        const Image image = render_exr(kProgram, with(view_args(size, 30, 20), {"--volume", "box:65", "--interp", "nearest",
                                       "--tf", tf, "--step", std::to_string(step)}), "box");
        double worst = 0.0, sum = 0.0;
        int count = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const Ray world_ray = camera.ray_through_pixel(x, y);
                const VoxelRay ray = voxel_ray(volume, world_ray);
                if (!ray.hit) continue;
                const double t_near = ray.t_near_mm, t_far = t_near + ray.length_mm;
                double b0, b1;
                std::vector<PiecewiseSegment> segments = {{t_near, t_far, 0.0}};
                if (box_interval(world_ray, lo, hi, b0, b1) && b0 < t_far && b1 > t_near) {
                    b0 = std::max(b0, t_near);
                    b1 = std::min(b1, t_far);
                    segments = {{t_near, b0, 0.0}, {b0, b1, 1.0}, {b1, t_far, 0.0}};
                }
                const EmissionAbsorption exact = exact_emission_absorption(
                    segments, [](double v) { return v > 0.5 ? kTau : 0.0; }, [](double) { return kColour; });
                const double error = max_channel_error(image.at(x, y), exact);
                worst = std::max(worst, error);
                sum += error;
                ++count;
            }
        std::printf("step %.1f mm: max error %.4f (bound %.4f), mean %.5f\n", step, worst, kTau * step, sum / count);
        EXPECT_LE(worst, kTau * step + 1e-5) << step;
    }
    std::filesystem::remove(tf);
}

// ---- the sphere, trilinear, against the analytic sphere -------------------------------------------
// With trilinear reconstruction the surface is blurred over a voxel, so the error against the
// analytic sphere (exact_emission_absorption over its chord) falls with the voxel size.
TEST(Ch03Composite, SphereConvergesToExactEmissionAbsorptionAsTheGridIsRefined) {
    const std::string tf = write_text("sphere.tf", "unit_distance_mm 1\nopacity 0 0\nopacity 1 0.05\n"
                                                   "colour 0 0.9 0.6 0.3\n");
    const int size = 48;
    const Camera camera = orbit_camera(glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), 30.0, 20.0, 30.0, size, size);
    std::vector<double> mean_error;
    for (int n : {33, 65, 129}) {
        const double spacing = kPhantomBoxMm / (n - 1);
        const Image image = render_exr(kProgram, with(view_args(size, 30, 20), {"--volume", "sphere:" + std::to_string(n),
                                       "--tf", tf, "--step", std::to_string(spacing / 4)}), "sphere");
        double sum = 0.0;
        int count = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const Ray ray = camera.ray_through_pixel(x, y);
                double t0, t1;
                if (!box_interval(ray, glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), t0, t1)) continue;
                const EmissionAbsorption exact = exact_emission_absorption(
                    piecewise_constant_segments("sphere", ray, t0, t1), [](double v) { return v * kTau; },
                    [](double) { return kColour; });
                sum += max_channel_error(image.at(x, y), exact);
                ++count;
            }
        mean_error.push_back(sum / count);
        std::printf("sphere:%d: mean error %.5f\n", n, sum / count);
    }
    EXPECT_LT(mean_error[1], 0.7 * mean_error[0]);
    EXPECT_LT(mean_error[2], 0.7 * mean_error[1]);
    EXPECT_LT(mean_error[2], 0.005);
    std::filesystem::remove(tf);
}

// ---- the step: with correction the picture stays, without it it does not ------------------------
// accuracy.md section 4: "images at step and step/2 agree only when corrected".  On the CT with
// ct-bone (the benchmark scene) and on the Shepp-Logan phantom: halving the step moves each pixel
// by the quadrature error alone with correction, by a large factor in opacity without.
TEST(Ch03Composite, HalvingTheStepChangesTheImageOnlyWithinABoundWithCorrection) {
    struct Scene { std::vector<std::string> args; const char* name; };
    std::vector<Scene> scenes = {{{"--volume", "shepp-logan:128"}, "shepp-logan"}};
    if (std::filesystem::exists(VR_CRANIUM_PATH)) scenes.push_back({{"--volume", VR_CRANIUM_PATH}, "CT"});
    for (const Scene& scene : scenes) {
        auto render = [&](const char* step, bool corrected) {
            std::vector<std::string> args = with(with(view_args(96, 0, 0), scene.args), {"--step", step});
            if (!corrected) args.push_back("--no-opacity-correction");
            return render_exr(kProgram, args, "halve");
        };
        double difference[2][2] = {{0, 0}, {0, 0}};   // [corrected?][mean, max]
        for (int corrected = 0; corrected < 2; ++corrected) {
            const Image coarse = render("1", corrected), fine = render("0.5", corrected);
            double sum = 0.0, worst = 0.0;
            for (std::size_t i = 0; i < coarse.rgba.size(); ++i)
                for (int c = 0; c < 3; ++c) {
                    const double d = std::abs(coarse.rgba[i][c] - fine.rgba[i][c]);
                    sum += d;
                    worst = std::max(worst, d);
                }
            difference[corrected][0] = sum / (3.0 * coarse.rgba.size());
            difference[corrected][1] = worst;
        }
        std::printf("%s, 1 mm vs 0.5 mm: corrected mean %.5f max %.4f; uncorrected mean %.5f max %.4f\n", scene.name,
                    difference[1][0], difference[1][1], difference[0][0], difference[0][1]);
        // The bound: a mean change below half an 8-bit level, and no pixel beyond 0.1 (a thin
        // bone edge that a 1 mm step half misses); uncorrected, the mean moves five times more
        // (measured: about 11 times, docs/03).
        EXPECT_LT(difference[1][0], 0.5 / 255.0) << scene.name;
        EXPECT_LT(difference[1][1], 0.1) << scene.name;
        EXPECT_GT(difference[0][0], 5.0 * difference[1][0]) << scene.name;
    }
}

// ---- back-to-front walks the same samples as march() ---------------------------------------------
TEST(Ch03Composite, SampleCountIsTheStepsOfEveryRay) {
    std::string output;
    render_exr(kProgram, {"--volume", "box:17", "--width", "32", "--height", "32", "--step", "1.3", "--frames", "1"},
               "count", &output);
    const Volume volume = make_builtin_volume("box:17");
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), 0, 0, 30, 32, 32);
    unsigned long long expected = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const VoxelRay ray = voxel_ray(volume, camera.ray_through_pixel(x, y));
            if (!ray.hit) continue;
            const RaySteps steps = ray_steps(ray.length_mm, 1.3f);
            expected += unsigned(steps.full_steps) + (steps.residual_mm > 0.0f);
        }
    EXPECT_NE(output.find("\"samples\": " + std::to_string(expected)), std::string::npos) << output;
}

// ---- the table's two helpers (common/transfer_function.h) ----------------------------------------
// The residual step's entry: its opacity for its own length, its colour scaled with it.
TEST(Ch03Table, ResidualStepGetsTheOpacityOfItsOwnLength) {
    const TransferFunction tf = load_transfer_function("ct-bone");
    const TransferTable table(tf, 0.5f, -1024.0f, 3071.0f);
    for (float v : {300.0f, 825.0f, 2000.0f}) {
        const glm::vec4 full = table.lookup(v);
        EXPECT_NEAR(table.lookup_for_length(v, 0.5f).a, full.a, 1e-6f);
        const glm::vec4 part = table.lookup_for_length(v, 0.2f);
        EXPECT_NEAR(part.a, 1.0f - std::pow(1.0f - full.a, 0.2f / 0.5f), 1e-6f) << v;
        EXPECT_NEAR(part.r / part.a, full.r / full.a, 1e-5f) << v;   // the same colour, less of it
        // Two residual pieces make the full step (accuracy.md section 4).
        EXPECT_NEAR(1.0f - (1.0f - part.a) * (1.0f - table.lookup_for_length(v, 0.3f).a), full.a, 1e-6f);
    }
    const TransferTable uncorrected(tf, 0.5f, -1024.0f, 3071.0f, 4096, false);
    EXPECT_EQ(uncorrected.lookup_for_length(825.0f, 0.2f), uncorrected.lookup(825.0f));
}

// Below invisible_below every lookup is exactly zero, and visibility starts within two entries
// above it (so the skip is exact and gives little away).
TEST(Ch03Table, EverythingBelowInvisibleBelowLooksUpExactlyZero) {
    const TransferTable table(load_transfer_function("ct-bone"), 0.4785156f, -1024.0f, 3071.0f);
    const float entry = (table.value_hi - table.value_lo) / float(table.rgba.size() - 1);
    EXPECT_GT(table.invisible_below, 145.0f);
    EXPECT_LT(table.invisible_below, 150.0f);   // ct-bone is transparent up to 150 HU
    for (float v = -1100.0f; v < table.invisible_below; v += 0.01f) ASSERT_EQ(table.lookup(v), glm::vec4(0.0f)) << v;
    EXPECT_EQ(table.lookup(std::nextafter(table.invisible_below, -INFINITY)), glm::vec4(0.0f));
    EXPECT_GT(table.lookup(table.invisible_below + 2.0f * entry).a, 0.0f);
    const std::string opaque = write_text("opaque.tf", "opacity 0 0.5\ncolour 0 1 1 1\n");
    EXPECT_EQ(TransferTable(load_transfer_function(opaque), 1.0f, 0.0f, 1.0f).invisible_below, -INFINITY);
    std::filesystem::remove(opaque);
}

// ---- determinism -----------------------------------------------------------------------------------
TEST(Ch03Threads, ImageIsBitIdenticalForAnyThreadCount) {
    std::vector<Image> images;
    for (const char* threads : {"1", "2", "7"})
        images.push_back(render_exr(kProgram, {"--volume", "shepp-logan:64", "--width", "64", "--height", "48",
                                               "--threads", threads}, "threads"));
    for (std::size_t i = 1; i < images.size(); ++i)
        EXPECT_EQ(0, std::memcmp(images[0].rgba.data(), images[i].rgba.data(), images[0].rgba.size() * sizeof(glm::vec4)));
}

// ---- bad input ------------------------------------------------------------------------------------
TEST(Ch03Errors, BadTransferFunctionFileIsOneLineNamingFileAndLineAndWritesNoImage) {
    const std::string tf = write_text("bad.tf", "unit_distance_mm 1\ncolour 0 1 1 1\nopacity 10 2\n");
    const std::string out = test_output_path("bad_tf.png");
    const ProgramResult result = run_program(kProgram, {"--volume", "sphere:8", "--tf", tf, "--out", out});
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.output.find(tf + ":3: opacity 2 is outside"), std::string::npos) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    std::filesystem::remove(tf);

    const ProgramResult missing = run_program(kProgram, {"--volume", "sphere:8", "--tf", "no/such.tf", "--out", out});
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_NE(missing.output.find("no/such.tf: no such file"), std::string::npos) << missing.output;
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Ch03Errors, OnlyTheCompositeRayFunction) {
    const std::string out = test_output_path("max.png");
    const ProgramResult result = run_program(kProgram, {"--volume", "sphere:8", "--ray", "max", "--out", out});
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.output.find("--ray"), std::string::npos) << result.output;
    EXPECT_FALSE(std::filesystem::exists(out));
}
