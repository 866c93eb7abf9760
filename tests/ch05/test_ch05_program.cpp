// Chapter 05 (docs/05_making_it_right.md): the program against chapter 04 and the ground truth.
//
//  * --jitter off is chapter 04 bit for bit (the offset 0.5 is chapter 04's midpoint);
//  * with --start-offset 0.5 still; and the midpoints converge as the step squared, where
//    samples at the steps' ends (--start-offset 0) converge only as the step;
//  * with jitter the image is the same for any thread count and every run (a pixel hash);
//  * pre-integration at a big step stays close to the exact emission-absorption of a box
//    transfer function on a linear ramp, where post-classification misses the box;
//  * shading never produces NaN or values outside [0, 1];
//  * a bad option writes no image.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "chapter_process.h"

namespace {

const std::string kProgram = CH05_PROGRAM;
const std::string kChapter04 = CH04_PROGRAM;

std::vector<std::string> small_view(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--width", "64", "--height", "48", "--azimuth", "25", "--elevation", "15"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

double max_difference(const Image& a, const Image& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::fabs(a.rgba[i][c] - b.rgba[i][c])));
    return worst;
}

bool same_pixels(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

}  // namespace

TEST(Chapter05, JitterOffIsChapter04BitForBit) {
    for (const std::string volume : {"shepp-logan:48", "aniso-sphere:32"})
        for (const std::string step : {"0.7", "3.1"}) {
            const auto args = small_view({"--volume", volume, "--step", step});
            auto with = args;
            with.insert(with.end(), {"--jitter", "off"});
            EXPECT_TRUE(same_pixels(render_exr(kChapter04, args, "ch04"), render_exr(kProgram, with, "ch05")))
                << volume << " step " << step;
        }
}

TEST(Chapter05, MidpointsConvergeAsTheStepSquaredTheStepsEndsAsTheStep) {
    // ramp:64 rises from 0 to 1 along x over 200 mm.  Opacity per mm and colour rise with the
    // value, so along a ray down x the emission and the transmittance change smoothly: the
    // sampled sum converges to the integral as step^2 with each step's sample at its midpoint
    // (accuracy.md section 3: the midpoint rule) and only as step at one end (a Riemann sum).
    const std::string tf = test_output_path("midpoints_smooth.tf");
    std::ofstream(tf) << "unit_distance_mm 1\nopacity 0 0\nopacity 1 0.02\ncolour 0 0 0 0\ncolour 1 1 1 1\n";
    const std::vector<std::string> view = {"--volume", "ramp:64", "--tf", tf, "--width", "24", "--height", "24",
                                           "--azimuth", "90", "--elevation", "0", "--fov", "10", "--ert", "0",
                                           "--jitter", "off"};
    auto render = [&](const std::string& step, const std::string& offset) {
        auto args = view;
        args.insert(args.end(), {"--step", step, "--start-offset", offset});
        return render_exr(kProgram, args, "midpoints_" + step + "_" + offset);
    };
    const Image reference = render("0.05", "0.5");
    auto red_error = [&](const Image& image) {   // the largest over the central pixels
        double worst = 0.0;
        for (int y = 6; y < 18; ++y)
            for (int x = 6; x < 18; ++x) worst = std::max(worst, double(std::fabs(image.at(x, y).r - reference.at(x, y).r)));
        return worst;
    };
    const double mid8 = red_error(render("8", "0.5")), mid4 = red_error(render("4", "0.5"));
    const double end8 = red_error(render("8", "0")), end4 = red_error(render("4", "0"));
    std::printf("[ch05] smooth ramp, red error at 8 and 4 mm: midpoints %.2e %.2e (ratio %.2f), "
                "steps' ends %.2e %.2e (ratio %.2f)\n", mid8, mid4, mid8 / mid4, end8, end4, end8 / end4);
    EXPECT_GT(mid8 / mid4, 3.0) << "midpoints: halving the step should quarter the error";
    EXPECT_GT(end8 / end4, 1.5) << "steps' ends: halving the step should halve the error";
    EXPECT_LT(end8 / end4, 2.8) << "steps' ends: first order, not second";
    EXPECT_LT(10.0 * mid4, end4) << "at 4 mm the midpoints are far closer than the steps' ends";
    auto half = view;
    half.insert(half.end(), {"--step", "3.1", "--start-offset", "0.5"});
    auto off = view;
    off.insert(off.end(), {"--step", "3.1"});
    EXPECT_TRUE(same_pixels(render_exr(kProgram, half, "midpoints_half"), render_exr(kProgram, off, "midpoints_jitter_off")))
        << "--start-offset 0.5 is --jitter off's default, chapter 04's midpoints";
    std::filesystem::remove(tf);
}

TEST(Chapter05, JitterIsTheSameForAnyThreadCountAndRun) {
    const auto args = small_view({"--volume", "shepp-logan:48", "--step", "2.5", "--jitter", "on"});
    auto one = args, two = args;
    one.insert(one.end(), {"--threads", "1"});
    two.insert(two.end(), {"--threads", "2"});
    const Image a = render_exr(kProgram, one, "t1"), b = render_exr(kProgram, two, "t2"), c = render_exr(kProgram, two, "t2b");
    EXPECT_TRUE(same_pixels(a, b));
    EXPECT_TRUE(same_pixels(b, c));
    auto off = args;
    off.back() = "off";
    EXPECT_GT(max_difference(a, render_exr(kProgram, off, "off")), 1e-3) << "jitter must move the samples";
}

TEST(Chapter05, PreIntegrationHoldsABoxTransferFunctionAtABigStep) {
    // ramp:64 rises from 0 to 1 along x over 200 mm; a box transfer function on [0.45, 0.55]
    // is a 20 mm slab of constant opacity per mm (0.1) across the volume.  Seen along x, every
    // ray crosses the whole slab: the exact alpha is 1 - 0.9^(20 / cos(angle)).
    const std::string tf = test_output_path("box.tf");
    std::ofstream(tf) << "unit_distance_mm 1\nopacity 0.45 0\nopacity 0.45 0.1\nopacity 0.55 0.1\n"
                         "opacity 0.55 0\ncolour 0 1 1 1\n";
    const std::vector<std::string> view = {"--volume", "ramp:64", "--tf", tf, "--width", "24", "--height", "24",
                                           "--azimuth", "90", "--elevation", "0", "--fov", "10", "--ert", "0",
                                           "--jitter", "off"};
    auto alpha_error = [&](const std::vector<std::string>& extra) {
        auto args = view;
        args.insert(args.end(), extra.begin(), extra.end());
        const Image image = render_exr(kProgram, args, "box");
        double worst = 0.0;
        for (int y = 6; y < 18; ++y)       // central pixels: rays through the whole slab, within
            for (int x = 6; x < 18; ++x) { // 2 degrees of the axis (cos > 0.999)
                const double exact = 1.0 - std::pow(0.9, 20.0);
                worst = std::max(worst, std::fabs(image.at(x, y).a - exact));
            }
        return worst;
    };
    // At a 50 mm step the samples (25, 75, 125 mm from the entry) straddle the slab.
    const double pre = alpha_error({"--step", "50", "--preintegrate"});
    const double post = alpha_error({"--step", "50"});
    std::printf("[ch05] box slab at a 50 mm step: alpha error %.4f pre-integrated, %.4f post-classified\n", pre, post);
    EXPECT_LT(pre, 0.02) << "pre-integration: the slab is integrated between samples";
    EXPECT_GT(post, 0.5) << "post-classification at a 50 mm step misses the 20 mm slab";
    EXPECT_LT(alpha_error({"--step", "0.5"}), 0.03) << "a fine step converges without it";
    std::filesystem::remove(tf);
}

TEST(Chapter05, ShadingIsFiniteAndInRangeEverywhere) {
    // box:24 is flat inside and outside the cube: zero gradients everywhere but at the faces.
    for (const std::string volume : {"box:24", "shepp-logan:48"}) {
        const Image image = render_exr(kProgram, small_view({"--volume", volume, "--shade"}), "shade");
        int bad = 0;
        for (const glm::vec4& p : image.rgba)
            for (int c = 0; c < 4; ++c) bad += !(p[c] >= 0.0f && p[c] <= 1.0f);
        EXPECT_EQ(bad, 0) << volume;
    }
}

TEST(Chapter05, BadOptionsWriteNoImage) {
    const std::string out = test_output_path("bad.png");
    for (const std::vector<std::string>& bad : {std::vector<std::string>{"--jitter", "maybe"},
                                               std::vector<std::string>{"--ray", "max", "--window", "5,1"},
                                               std::vector<std::string>{"--ray", "min"},
                                               std::vector<std::string>{"--start-offset", "0.2"},
                                               std::vector<std::string>{"--jitter", "off", "--start-offset", "1.5"}}) {
        auto args = small_view({"--volume", "sphere:16", "--out", out});
        args.insert(args.end(), bad.begin(), bad.end());
        const ProgramResult result = run_program(kProgram, args);
        EXPECT_NE(result.exit_code, 0) << result.output;
        EXPECT_FALSE(std::filesystem::exists(out));
        EXPECT_NE(result.output.find("error"), std::string::npos) << result.output;
    }
}
