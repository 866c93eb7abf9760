// Chapter 04 (docs/04_front_to_back.md): front to back equals back to front, and early ray
// termination stays within its bound (../shared/reference/accuracy.md section 6,
// ../shared/reference/pitfalls.md, "Compositing order").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera.h"
#include "chapter_process.h"
#include "ray_march.h"
#include "sampler.h"
#include "transfer_function.h"
#include "volume_source.h"

namespace {

const std::string kProgram = CH04_PROGRAM;
const std::string kChapter03 = CH03_PROGRAM;
const std::string kPhantomTf = VR_SOURCE_DIR "/data/tf/phantom.tf";

struct Scene {
    std::string name;
    std::vector<std::string> args;   // --volume and --tf
    std::string volume;
    std::string tf;
};

std::vector<Scene> scenes() {
    std::vector<Scene> list = {{"shepp-logan", {"--volume", "shepp-logan:96", "--tf", kPhantomTf}, "shepp-logan:96", kPhantomTf}};
    if (std::filesystem::exists(VR_CRANIUM_PATH))
        list.push_back({"CT", {"--volume", VR_CRANIUM_PATH, "--tf", "ct-bone"}, VR_CRANIUM_PATH, "ct-bone"});
    return list;
}

const std::vector<std::string> kView = {"--width", "96", "--height", "96", "--azimuth", "20", "--elevation", "10"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// Largest difference over all channels, relative to the largest value either image holds.
double max_relative_difference(const Image& a, const Image& b) {
    double difference = 0.0, largest = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 4; ++c) {
            difference = std::max(difference, double(std::abs(a.rgba[i][c] - b.rgba[i][c])));
            largest = std::max({largest, double(std::abs(a.rgba[i][c])), double(std::abs(b.rgba[i][c]))});
        }
    return largest > 0.0 ? difference / largest : difference;
}

// accuracy.md section 6: front to back and back to front agree in real arithmetic; in float they
// differ by about n u c_max for n samples (n ~ 500 here, u = 6e-8): 1e-5 relative.
constexpr double kFloatRounding = 1e-5;

// A small stand-alone renderer over the same samples as the chapters (march(), the table, the
// same camera), with the compositing update as a parameter: the correct one, and the ordering
// bug of pitfalls.md.
enum class Update { front_to_back, buggy_order };

Image composite_in_test(const Scene& scene, Update update) {
    const Volume volume = open_volume(scene.volume);
    const TransferFunction tf = load_transfer_function(scene.tf);
    const float step = float(0.5 * std::min({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z}));
    const TransferTable table(tf, step, volume.value_min, volume.value_max);
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), 20.0, 10.0, 30.0, 96, 96);
    Image image(96, 96);
    visit_voxels(volume, [&](const auto* voxels) {
        const VoxelGrid grid(volume, voxels);
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                const VoxelRay ray = voxel_ray(volume, camera.ray_through_pixel(x, y));
                glm::vec3 colour(0.0f);
                float alpha = 0.0f;
                if (ray.hit)
                    march(ray, step, [&](glm::vec3 p, float length) {
                        const float value = grid.linear_in_box(p);
                        const glm::vec4 s = length < step ? table.lookup_for_length(value, length) : table.lookup(value);
                        if (update == Update::front_to_back) {
                            colour += (1.0f - alpha) * glm::vec3(s);           // C' += (1 - A') a c
                        } else {
                            colour = glm::vec3(s) + (1.0f - s.a) * alpha * colour;   // C = a c + (1 - a) A C
                        }
                        alpha += (1.0f - alpha) * s.a;
                        return true;
                    });
                image.at(x, y) = glm::vec4(colour, alpha);
            }
    });
    return image;
}

}  // namespace

// ---- front to back == back to front (epsilon = 0) ------------------------------------------------
// The test that catches the compositing-order bug (pitfalls.md, first item).
TEST(Ch04Order, FrontToBackWithoutTerminationEqualsChapter03) {
    for (const Scene& scene : scenes()) {
        const Image back_to_front = render_exr(kChapter03, with(kView, scene.args), "btf");
        const Image front_to_back = render_exr(kProgram, with(with(kView, scene.args), {"--ert", "0"}), "ftb");
        const double difference = max_relative_difference(front_to_back, back_to_front);
        std::printf("%s: chapter 04 --ert 0 vs chapter 03: %.2g relative\n", scene.name.c_str(), difference);
        EXPECT_LE(difference, kFloatRounding) << scene.name;
    }
}

// The same comparison catches the bug: the test's own renderer with the correct update matches
// chapter 03 (so it walks the same samples), and with the buggy order it fails by far.
TEST(Ch04Order, TheOrderingBugFailsTheSameComparison) {
    for (const Scene& scene : scenes()) {
        const Image back_to_front = render_exr(kChapter03, with(kView, scene.args), "btf");
        const double correct = max_relative_difference(composite_in_test(scene, Update::front_to_back), back_to_front);
        const double buggy = max_relative_difference(composite_in_test(scene, Update::buggy_order), back_to_front);
        std::printf("%s: correct update %.2g, buggy order %.3f relative\n", scene.name.c_str(), correct, buggy);
        EXPECT_LE(correct, kFloatRounding) << scene.name;
        EXPECT_GT(buggy, 100 * kFloatRounding) << scene.name;
    }
}

// ---- early ray termination: the bound --------------------------------------------------------------
// Stopping at A' >= 1 - epsilon leaves out at most (1 - A') * c_max <= epsilon * c_max of colour
// and epsilon of opacity (docs/04, eq. 5).  c_max = 1 for both transfer functions here.  Every
// pixel is checked; the larger epsilon also shows that the bound is nearly reached (the test could
// fail), and that termination saves samples.
TEST(Ch04Termination, EveryPixelWithinEpsilonTimesTheBrightestColour) {
    for (const Scene& scene : scenes()) {
        const Image exact = render_exr(kProgram, with(with(kView, scene.args), {"--ert", "0"}), "ert0");
        for (const char* epsilon_text : {"0.001953125", "0.05"}) {
            const double epsilon = std::stod(epsilon_text);
            const Image early = render_exr(kProgram, with(with(kView, scene.args), {"--ert", epsilon_text}), "ert");
            double worst_colour = 0.0, worst_alpha = 0.0;
            for (std::size_t i = 0; i < exact.rgba.size(); ++i) {
                for (int c = 0; c < 3; ++c)
                    worst_colour = std::max(worst_colour, double(std::abs(exact.rgba[i][c] - early.rgba[i][c])));
                worst_alpha = std::max(worst_alpha, double(std::abs(exact.rgba[i].a - early.rgba[i].a)));
            }
            std::printf("%s, epsilon %s: max colour error %.5f, alpha error %.5f (bound %.5f)\n", scene.name.c_str(),
                        epsilon_text, worst_colour, worst_alpha, epsilon);
            EXPECT_LE(worst_colour, epsilon * 1.0 + kFloatRounding) << scene.name;
            EXPECT_LE(worst_alpha, epsilon + kFloatRounding) << scene.name;
            if (epsilon == 0.05) {
                EXPECT_GT(worst_alpha, 0.2 * epsilon) << scene.name;   // the bound is not vacuous
            }
        }
    }
}

namespace {
unsigned long long json_number(const std::string& json, const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\": ");
    if (at == std::string::npos) return 0;
    return std::stoull(json.substr(at + key.size() + 4));
}
}  // namespace

// On the benchmark scene the bone stops rays: fewer samples than steps.  With --ert 0 every
// step is sampled.
TEST(Ch04Termination, TakesStrictlyFewerSamplesOnTheCtBoneScene) {
    if (!std::filesystem::exists(VR_CRANIUM_PATH)) GTEST_SKIP() << "no CT at " << VR_CRANIUM_PATH;
    std::string output;
    render_exr(kProgram, {"--volume", VR_CRANIUM_PATH, "--tf", "ct-bone", "--width", "128", "--height", "128",
                          "--frames", "1"}, "ct_samples", &output);
    const unsigned long long samples = json_number(output, "samples"), steps = json_number(output, "samples_without_ert");
    std::printf("%llu samples, %llu without termination\n", samples, steps);
    EXPECT_GT(steps, 0u);
    EXPECT_LT(samples, steps);
    render_exr(kProgram, {"--volume", VR_CRANIUM_PATH, "--tf", "ct-bone", "--width", "128", "--height", "128",
                          "--frames", "1", "--ert", "0"}, "ct_samples0", &output);
    EXPECT_EQ(json_number(output, "samples"), json_number(output, "samples_without_ert"));
}

// ---- invisible cells ---------------------------------------------------------------------------------
// Skipping the samples of cells the transfer function cannot see changes no pixel, not even in
// the last bit (docs/04, eq. 6): on the CT with ct-bone (bone starts at 150 HU, so air and soft
// tissue are invisible) and on the phantom, with both reconstructions.
TEST(Ch04Skipping, InvisibleCellsLeaveTheImageBitIdentical) {
    for (const Scene& scene : scenes())
        for (const char* interp : {"linear", "nearest"}) {
            const std::vector<std::string> args = with(with(kView, scene.args), {"--interp", interp});
            const Image skipped = render_exr(kProgram, args, "skip");
            const Image every = render_exr(kProgram, with(args, {"--no-skip"}), "noskip");
            EXPECT_EQ(0, std::memcmp(skipped.rgba.data(), every.rgba.data(), skipped.rgba.size() * sizeof(glm::vec4)))
                << scene.name << " " << interp;
        }
}

// ---- determinism -----------------------------------------------------------------------------------
TEST(Ch04Threads, ImageIsBitIdenticalForAnyThreadCount) {
    std::vector<Image> images;
    for (const char* threads : {"1", "2", "7"})
        images.push_back(render_exr(kProgram, {"--volume", "shepp-logan:64", "--width", "64", "--height", "48",
                                               "--threads", threads}, "threads"));
    for (std::size_t i = 1; i < images.size(); ++i)
        EXPECT_EQ(0, std::memcmp(images[0].rgba.data(), images[i].rgba.data(), images[0].rgba.size() * sizeof(glm::vec4)));
}

// ---- bad input ------------------------------------------------------------------------------------
TEST(Ch04Errors, BadEpsilonIsRefusedAndWritesNoImage) {
    const std::string out = test_output_path("bad_ert.png");
    for (const char* bad : {"-0.1", "2", "x"}) {
        const ProgramResult result = run_program(kProgram, {"--volume", "sphere:8", "--ert", bad, "--out", out});
        EXPECT_NE(result.exit_code, 0) << bad;
        EXPECT_NE(result.output.find("--ert"), std::string::npos) << result.output;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}
