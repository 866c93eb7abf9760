// Chapter 06 (docs/06_making_it_fast.md): the program makes chapter 04's image (chapter 05's
// --jitter off for MIP) bit for bit, whatever it skips, however its threads share the pixels:
//  * composite against chapter 04 and MIP (--refine-peak off) against chapter 05, on phantoms and the CT, over
//    steps, reconstructions, views (a grazing one and one from inside the box) and cell sizes;
//  * the same for --skip leap, cells and off, --tiles on and off, tile sides, 1 and 2 threads, with and
//    without the ray bounds (--ray-bounds), walking or stepping after the first hit (--after-hit) or from
//    the bounds (--approach, composite and MIP), and stepping four samples at a time or one (--simd);
//  * early termination stays within its bound, eps times the brightest colour;
//  * refining MIP's peak brings it closer to the converged image and never darkens a pixel;
//  * skipping really leaves samples out (the "samples" count), and bad options write no image.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "chapter_process.h"

namespace {

const std::string kProgram = CH06_PROGRAM;
const std::string kChapter04 = CH04_PROGRAM;
const std::string kChapter05 = CH05_PROGRAM;

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& extra) {
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
}

bool same_pixels(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba == b.rgba;
}

// The scenes: phantoms at several steps and views, and the CT where it has been fetched.
std::vector<std::vector<std::string>> scenes() {
    std::vector<std::vector<std::string>> out = {
        {"--volume", "shepp-logan:48", "--width", "48", "--height", "40", "--azimuth", "25", "--elevation", "15"},
        {"--volume", "shepp-logan:48", "--width", "40", "--height", "40", "--step", "3.3", "--interp", "nearest"},
        {"--volume", "aniso-sphere:33", "--width", "37", "--height", "29", "--azimuth", "-70", "--elevation", "60",
         "--step", "0.9"},
        {"--volume", "box:24", "--width", "40", "--height", "40", "--azimuth", "35", "--elevation", "0"},   // grazing
        {"--volume", "sphere:32", "--width", "40", "--height", "40", "--distance", "0.2", "--fov", "100"},  // inside
    };
    if (std::filesystem::exists(VR_CRANIUM_PATH))
        out.push_back({"--volume", VR_CRANIUM_PATH, "--width", "64", "--height", "64", "--azimuth", "20", "--elevation", "10"});
    return out;
}

// The "samples" count of a --frames JSON line (-1 when there is none).
double samples_of(const std::string& output) {
    const std::size_t at = output.find("\"samples\": ");
    return at == std::string::npos ? -1.0 : std::stod(output.substr(at + 11));
}

// Every scene as it is and at a step of 0.4 (unless it has its own), for one timed frame: the
// arguments, and the step for messages ("" for the scene's own).
std::vector<std::pair<std::vector<std::string>, std::string>> scenes_at_two_steps() {
    std::vector<std::pair<std::vector<std::string>, std::string>> out;
    for (const auto& scene : scenes())
        for (const std::string step : {"", "0.4"}) {
            auto args = with(scene, {"--frames", "1"});
            if (!step.empty()) {
                if (std::find(scene.begin(), scene.end(), "--step") != scene.end()) continue;   // it has its own
                args = with(args, {"--step", step});
            }
            out.emplace_back(args, step);
        }
    return out;
}

// Every scene at two steps, with `extra` arguments, rendered with `option` set to `a` and to `b`:
// the same pixels, the same count of samples read (unless `same_count` is false), and some read.
void expect_same_pixels_and_samples_either_way(const std::string& option, const std::string& a, const std::string& b,
                                               const std::vector<std::string>& extra = {}, bool same_count = true) {
    for (const auto& [scene_args, step] : scenes_at_two_steps()) {
        const auto args = with(scene_args, extra);
        const std::string& volume = args[1];
        std::string output_a, output_b;
        const Image image_a = render_exr(kProgram, with(args, {option, a}), "either_a", &output_a);
        const Image image_b = render_exr(kProgram, with(args, {option, b}), "either_b", &output_b);
        EXPECT_TRUE(same_pixels(image_a, image_b)) << volume << " step " << step << ": " << option << " " << a << " / " << b;
        if (same_count) {
            EXPECT_EQ(samples_of(output_a), samples_of(output_b)) << volume << " step " << step << ": " << option;
        }
        EXPECT_GT(samples_of(output_b), 0.0) << volume << ": " << option << " " << b;
    }
}

}  // namespace

TEST(Chapter06, CompositeIsChapter04BitForBit) {
    for (const auto& scene : scenes()) {
        const Image reference = render_exr(kChapter04, scene, "ch04");
        for (const std::string cell : {"4", "8", "3"})
            EXPECT_TRUE(same_pixels(reference, render_exr(kProgram, with(scene, {"--cell", cell}), "ch06")))
                << scene[1] << " cell " << cell;
    }
}

TEST(Chapter06, MipIsChapter05WithoutJitterBitForBit) {
    for (const auto& scene : scenes()) {
        const Image reference = render_exr(kChapter05, with(scene, {"--ray", "max", "--jitter", "off"}), "ch05");
        EXPECT_TRUE(same_pixels(reference, render_exr(kProgram, with(scene, {"--ray", "max", "--refine-peak", "off"}),
                                                      "ch06"))) << scene[1];
    }
}

// MIP's maximum lies between samples, up to half a step from the brightest one.  Refining the
// peak (docs/06, eq. 4: two more samples a quarter step either side of it) must bring the image
// closer to the converged one (step 0.05 mm, refined).  At a kink of the trilinear field, the
// usual place of the maximum, the error is the slope times the distance to the nearest sample:
// on average h/4 without the probes, h/16 with them, so the ideal RMSE ratio is 1/4; a peak more
// than half a step from the brightest sample (unequal slopes either side) gains less.  Bound:
// 0.7 (measured 0.41 and 0.53 here, 0.33-0.67 over three phantoms and steps of 0.5-8 mm, 0.5 on
// the CT, docs/06).  The probes only add samples, so no pixel may get darker.
TEST(Chapter06, RefiningThePeakBringsMipCloserToConverged) {
    for (const std::string volume : {"marschner-lobb:41", "shepp-logan:48"}) {
        const std::vector<std::string> scene = {"--volume", volume, "--width", "48", "--height", "48", "--azimuth", "30",
                                                "--elevation", "20", "--ray", "max"};
        const Image converged = render_exr(kProgram, with(scene, {"--step", "0.05"}), "converged");
        const Image plain = render_exr(kProgram, with(scene, {"--step", "2", "--refine-peak", "off"}), "plain");
        const Image refined = render_exr(kProgram, with(scene, {"--step", "2", "--refine-peak", "on"}), "refined");
        ASSERT_EQ(plain.rgba.size(), converged.rgba.size());
        ASSERT_EQ(refined.rgba.size(), converged.rgba.size());
        double plain_sq = 0.0, refined_sq = 0.0;
        int darker = 0, brighter = 0;
        for (std::size_t i = 0; i < converged.rgba.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                plain_sq += std::pow(double(plain.rgba[i][c]) - double(converged.rgba[i][c]), 2);
                refined_sq += std::pow(double(refined.rgba[i][c]) - double(converged.rgba[i][c]), 2);
                darker += refined.rgba[i][c] < plain.rgba[i][c];
                brighter += refined.rgba[i][c] > plain.rgba[i][c];
            }
        const double n = 3.0 * double(converged.rgba.size());
        const double plain_rmse = std::sqrt(plain_sq / n), refined_rmse = std::sqrt(refined_sq / n);
        EXPECT_GT(plain_rmse, 1e-3) << volume << ": the coarse step should be visibly wrong without the probes";
        EXPECT_LE(refined_rmse, 0.7 * plain_rmse) << volume << " plain " << plain_rmse << " refined " << refined_rmse;
        EXPECT_EQ(darker, 0) << volume;
        EXPECT_GT(brighter, int(0.1 * n)) << volume << ": the probes should act on many pixels";
    }
}

TEST(Chapter06, SkippingTilesAndThreadsNeverChangeThePixels) {
    const auto scene = scenes()[0];
    for (const std::string ray : {"composite", "max"}) {
        const Image reference = render_exr(kProgram, with(scene, {"--ray", ray, "--skip", "off", "--tiles", "off",
                                                                  "--threads", "1"}), "plain");
        for (const std::string skip : {"leap", "cells", "off"})
            for (const std::string tiles : {"on", "off"})
                for (const std::string threads : {"1", "2"})
                    EXPECT_TRUE(same_pixels(reference, render_exr(kProgram, with(scene, {"--ray", ray, "--skip", skip,
                                                                  "--tiles", tiles, "--threads", threads}), "variant")))
                        << ray << " --skip " << skip << " --tiles " << tiles << " --threads " << threads;
        for (const std::string tile : {"1", "7", "8", "64"})   // 7: tiles cut at the image's edges
            EXPECT_TRUE(same_pixels(reference, render_exr(kProgram, with(scene, {"--ray", ray, "--tile-pixels", tile,
                                                                                 "--threads", "2"}), "variant")))
                << ray << " --tile-pixels " << tile;
    }
}

// After a ray's first sample that may show it goes on sample by sample, and back to the walk after
// kWalkAgain samples that cannot (eq. 7): the image is the same as walking all the way, on every
// scene, and so is the count of samples read for these transfer functions, which show everything
// above a value.  A band transfer function (opaque only between two values) leaves cells above
// the band that the walk skips but whose voxel cells pass eq. 5's test: sample by sample reads
// those too (they add exactly nothing), so there only the pixels are compared, and the count can
// only grow.
TEST(Chapter06, SteppingAfterTheHitNeverChangesThePixels) {
    auto band_tf = [](const std::string& name, double lo, double hi, double outside_lo, double outside_hi) {
        const std::string path = test_output_path(name);
        std::ofstream(path) << "unit_distance_mm 1\nopacity " << outside_lo << " 0\nopacity " << lo << " 0.6\nopacity "
                            << hi << " 0.6\nopacity " << outside_hi << " 0\ncolour " << outside_lo << " 1 0.8 0.6\n";
        return path;
    };
    const std::string phantom_band = band_tf("band_phantom.tf", 0.26, 0.34, 0.24, 0.36);
    const std::string ct_band = band_tf("band_ct.tf", 300, 360, 290, 370);
    for (const auto& [args, step] : scenes_at_two_steps()) {
        const std::string& volume = args[1];
        std::string output_cells, output_samples;
        const Image cells = render_exr(kProgram, with(args, {"--after-hit", "cells"}), "walk", &output_cells);
        const Image samples = render_exr(kProgram, with(args, {"--after-hit", "samples"}), "step", &output_samples);
        EXPECT_TRUE(same_pixels(cells, samples)) << volume << " step " << step;
        EXPECT_EQ(samples_of(output_cells), samples_of(output_samples)) << volume << " step " << step;
        const std::string band = volume == VR_CRANIUM_PATH ? ct_band : phantom_band;
        std::string band_cells_output, band_samples_output;
        const Image band_cells = render_exr(kProgram, with(args, {"--tf", band, "--after-hit", "cells"}), "band_walk",
                                            &band_cells_output);
        const Image band_samples = render_exr(kProgram, with(args, {"--tf", band}), "band_step", &band_samples_output);
        EXPECT_TRUE(same_pixels(band_cells, band_samples)) << volume << " band, step " << step;
        EXPECT_GE(samples_of(band_samples_output), samples_of(band_cells_output)) << volume << " band";
        EXPECT_GT(samples_of(band_cells_output), 0.0) << volume << " band: the band should show";
    }
}

// With ray bounds a ray goes sample by sample from where its bounds begin instead of walking the
// cells to its first sample that may show (--approach step, eq. 7): the samples before t_begin lie
// in skipped cells, so the image is the walk's, on every scene at two steps, and so is the count
// of samples read for these transfer functions (a band one could only add reads that add nothing,
// as above).  It fails for a build that starts two samples late (tried; one sample late still
// falls in front of every object here, inside the bounds' margin, and passes).
TEST(Chapter06, SteppingFromTheBoundsNeverChangesThePixels) {
    expect_same_pixels_and_samples_either_way("--approach", "walk", "step");
}

// Four samples at a time (four_samples.h) computes each lane as the scalar code computes one sample,
// and takes the same bit tests and the same samples in the same order: the image and the count of
// samples read are those of one at a time, on every scene and at two steps (on a processor without
// SSE2 both are one at a time and the test passes trivially; chapter 06's --help says so).  It fails
// if a lane's position differs by a rounding (k + 0.5001 instead of k + 1/2) or if the lanes' cells
// are read in the wrong order (both tried), or if the lanes that show are composited highest first, or
// if the lanes after the one that makes the ray opaque are still counted as read (both tried).  Without
// ray bounds a ray walks again after kWalkAgain misses in a row, which may come inside a group of four.
TEST(Chapter06, FourSamplesAtATimeNeverChangeThePixels) {
    expect_same_pixels_and_samples_either_way("--simd", "off", "on");
    expect_same_pixels_and_samples_either_way("--simd", "off", "on", {"--ray-bounds", "off"});
}

// MIP with ray bounds goes sample by sample between them, testing each sample's voxel cell against
// the maximum so far (eq. 8, 8'), four samples at a time: the image is the walk's (which tests the
// macro cells first), on every scene at two steps, and the four lanes take the same samples as one
// at a time.  (The walk's count differs a little: a macro cell's float maximum can skip a sample
// that the voxel cell's level, rounded up to the next of 254 steps of the window, lets through.)
// It fails for a build that takes the four lanes in reverse order (tried: where two lanes tie, the
// later one becomes the peak that eq. 4 refines, and the probes land elsewhere); a build whose
// levels round down instead of up fails MipIsChapter05WithoutJitterBitForBit instead (tried: both
// approaches use the levels, so they agree with each other and not with chapter 05).
TEST(Chapter06, MipSteppingAndFourLanesNeverChangeThePixels) {
    expect_same_pixels_and_samples_either_way("--approach", "walk", "step", {"--ray", "max"}, false);
    expect_same_pixels_and_samples_either_way("--simd", "off", "on", {"--ray", "max"});
}

// The ray bounds (eq. 6) only leave out samples the walk would skip: with and without them the
// image is the same on every scene (a grazing view, the eye inside the box) and for both ray
// functions, and on these scenes so is the count of samples interpolated (a walk restarted at
// t_first can round a cell face differently and move a sample on it to the next cell: 5 of 6.5
// million on the benchmark's MIP, docs/06; never a pixel).  Both walk (--approach walk): what
// stepping from the bounds changes is compared on its own above.
TEST(Chapter06, RayBoundsNeverChangeThePixels) {
    // (--skip cells with the bounds is compared with --skip off, which has none, above.)
    for (const auto& scene : scenes())
        for (const std::string ray : {"composite", "max"}) {
            std::string output_off, output_on;
            const auto args = with(scene, {"--ray", ray, "--frames", "1", "--approach", "walk"});
            const Image off = render_exr(kProgram, with(args, {"--ray-bounds", "off"}), "bounds_off", &output_off);
            const Image on = render_exr(kProgram, with(args, {"--ray-bounds", "on"}), "bounds_on", &output_on);
            EXPECT_TRUE(same_pixels(off, on)) << scene[1] << " " << ray;
            EXPECT_EQ(samples_of(output_off), samples_of(output_on)) << scene[1] << " " << ray;
            EXPECT_GT(samples_of(output_on), 0.0) << scene[1] << " " << ray;
        }
}

TEST(Chapter06, EarlyTerminationStaysWithinItsBound) {
    const auto scene = scenes()[0];
    const Image full = render_exr(kProgram, with(scene, {"--ert", "0"}), "full");
    for (const double eps : {1e-3, 1e-2, 0.1}) {
        const Image early = render_exr(kProgram, with(scene, {"--ert", std::to_string(eps)}), "early");
        double worst = 0.0;
        for (std::size_t i = 0; i < full.rgba.size(); ++i)
            for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::fabs(full.rgba[i][c] - early.rgba[i][c])));
        EXPECT_LE(worst, eps * 1.0 + 1e-6) << "eps " << eps << " (colours are at most 1)";
        if (eps >= 0.1) { EXPECT_GT(worst, 1e-4) << "a loose eps should change something"; }
    }
}

TEST(Chapter06, SkippingLeavesSamplesOut) {
    auto samples = [&](const std::vector<std::string>& extra) {
        std::string output;
        render_exr(kProgram, with(with(scenes()[0], {"--frames", "1"}), extra), "count", &output);
        const std::size_t at = output.find("\"samples\": ");
        return at == std::string::npos ? -1.0 : std::stod(output.substr(at + 11));
    };
    const double off = samples({"--skip", "off"}), cells = samples({"--skip", "cells"}), leap = samples({"--skip", "leap"});
    EXPECT_GT(off, 0.0);
    EXPECT_LT(cells, 0.9 * off);
    EXPECT_LE(leap, cells);
}

TEST(Chapter06, BadOptionsWriteNoImage) {
    const std::string out = test_output_path("bad.png");
    for (const std::vector<std::string>& bad : {std::vector<std::string>{"--cell", "0"},
                                               std::vector<std::string>{"--skip", "maybe"},
                                               std::vector<std::string>{"--ray", "max", "--window", "1"}}) {
        const ProgramResult result = run_program(kProgram, with({"--volume", "sphere:16", "--width", "8", "--height", "8",
                                                                 "--out", out}, bad));
        EXPECT_NE(result.exit_code, 0) << result.output;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}
