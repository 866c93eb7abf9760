// Chapter 02 (docs/02_sampling.md): the program's images against the ground truth.
//
// Each test runs ch02_sampling, has it write a float EXR, and compares every pixel with what the
// analytic phantoms say the ray function should give along the same camera ray
// (tests/support/ground_truth.h, ../shared/reference/accuracy.md sections 1-3).  Phantoms are
// shown with --window 0,1, so a pixel is the ray function's value itself.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera.h"
#include "chapter_process.h"
#include "ground_truth.h"
#include "phantoms.h"
#include "ray_march.h"
#include "sampler.h"
#include "volume_file.h"

namespace {

const std::string kProgram = CH02_PROGRAM;
constexpr double kPhantomBoxMm = 200.0;   // built-in phantoms fill [0, 200]^3 mm

struct View {
    int size = 64;            // image width = height, pixels
    double azimuth = 30.0;    // degrees
    double elevation = 20.0;  // degrees
    double distance = 1.0;    // --distance
};

std::vector<std::string> view_args(const View& view) {
    return {"--width", std::to_string(view.size), "--height", std::to_string(view.size),
            "--azimuth", std::to_string(view.azimuth), "--elevation", std::to_string(view.elevation),
            "--distance", std::to_string(view.distance)};
}

Camera phantom_camera(const View& view) {
    return orbit_camera(glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), view.azimuth, view.elevation, 30.0,
                        view.size, view.size, view.distance);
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

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

// Slope of log(error) against log(step): the order of convergence.
double fitted_order(const std::vector<double>& steps, const std::vector<double>& errors) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(steps.size());
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const double x = std::log(steps[i]), y = std::log(errors[i]);
        sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

// ---- the average against the exact integral (accuracy.md section 3) ----------------------------
// The rendered average of sphere:N differs from the analytic one only where trilinear
// reconstruction blurs the surface over a voxel, so the error falls with the voxel size.
TEST(Ch02Average, SphereConvergesToTheExactIntegralAsTheGridIsRefined) {
    const View view;
    const Camera camera = phantom_camera(view);
    std::vector<double> voxel_mm, mean_error;
    for (int n : {33, 65, 129}) {
        const double spacing = kPhantomBoxMm / (n - 1);
        const Image image = render_exr(kProgram, with(view_args(view), {"--volume", "sphere:" + std::to_string(n),
                                       "--ray", "average", "--window", "0,1", "--step", std::to_string(spacing / 4)}),
                                       "avg_sphere");
        double sum = 0.0, worst = 0.0;
        int count = 0;
        for (int y = 0; y < view.size; ++y)
            for (int x = 0; x < view.size; ++x) {
                const Ray ray = camera.ray_through_pixel(x, y);
                double t0, t1;
                if (!box_interval(ray, glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), t0, t1)) continue;
                if (t1 - t0 < 20.0) continue;   // short corner rays: the average of a few mm
                const double exact = exact_integral("sphere", ray, t0, t1) / (t1 - t0);
                const double error = std::abs(double(image.at(x, y).r) - exact);
                sum += error;
                worst = std::max(worst, error);
                ++count;
            }
        ASSERT_GT(count, view.size * view.size / 3);
        voxel_mm.push_back(spacing);
        mean_error.push_back(sum / count);
        // Bound per pixel: the blurred shell is at most one voxel diagonal deep on each side of
        // the surface, met twice, out of a path of >= 20 mm.
        EXPECT_LT(worst, 2.0 * std::sqrt(3.0) * spacing / 20.0) << "sphere:" << n;
        std::printf("sphere:%d  voxel %.3f mm  mean |error| %.5f  max %.5f\n", n, spacing, sum / count, worst);
    }
    const double order = fitted_order(voxel_mm, mean_error);
    std::printf("order in the voxel size: %.2f\n", order);
    EXPECT_GT(order, 0.8);   // the surface blur shrinks with the voxel
}

// ---- MIP against the exact maximum ---------------------------------------------------------------
// exact_max is 1 over the sphere's silhouette and 0 outside.  A ray that passes two voxels inside
// the surface meets cells whose eight corners are all 1, so trilinear MIP is exactly 1 there;
// two voxels outside, exactly 0.  Only the band in between may differ.
TEST(Ch02Mip, SphereIsExactAwayFromTheSurface) {
    const View view;
    const Camera camera = phantom_camera(view);
    const int n = 64;
    const double spacing = kPhantomBoxMm / (n - 1), radius_mm = kSphereRadius * kPhantomMmPerUnit;
    const Image image = render_exr(kProgram, with(view_args(view), {"--volume", "sphere:64", "--ray", "max",
                                                                    "--window", "0,1"}), "mip_sphere");
    const glm::dvec3 centre(kPhantomBoxMm / 2);
    int inside = 0, outside = 0;
    for (int y = 0; y < view.size; ++y)
        for (int x = 0; x < view.size; ++x) {
            const Ray ray = camera.ray_through_pixel(x, y);
            double t0, t1;
            if (!box_interval(ray, glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), t0, t1)) continue;
            const double exact = exact_max("sphere", ray, t0, t1);
            const double miss_distance = glm::length(glm::cross(centre - ray.origin, ray.direction));
            const float mip = image.at(x, y).r;
            if (miss_distance < radius_mm - 2.0 * std::sqrt(3.0) * spacing) {
                EXPECT_EQ(exact, 1.0);
                EXPECT_EQ(mip, 1.0f) << x << "," << y;
                ++inside;
            } else if (miss_distance > radius_mm + 2.0 * std::sqrt(3.0) * spacing) {
                EXPECT_EQ(exact, 0.0);
                EXPECT_EQ(mip, 0.0f) << x << "," << y;
                ++outside;
            } else {
                EXPECT_GE(mip, 0.0f);
                EXPECT_LE(mip, 1.0f);
            }
        }
    EXPECT_GT(inside, 300);
    EXPECT_GT(outside, 100);
}

// ---- the order of the midpoint rule in the step ------------------------------------------------
namespace {

// Integral of the trilinear interpolant of `volume` along `ray` over its whole length, exactly:
// inside one cell the interpolant is a cubic in t, which 2-point Gauss-Legendre integrates
// exactly; the cells are cut at every integer plane the ray crosses.  Evaluated in double.
double trilinear_integral(const Volume& volume, const VoxelRay& ray) {
    const float* v = volume.voxels<float>();
    auto value = [&](glm::dvec3 p) {
        const glm::ivec3 last = volume.dims - 2;
        const glm::ivec3 i = glm::clamp(glm::ivec3(glm::floor(p)), glm::ivec3(0), last);
        const glm::dvec3 f = p - glm::dvec3(i);
        double sum = 0.0;
        for (int c = 0; c < 8; ++c) {
            const glm::ivec3 o(c & 1, (c >> 1) & 1, (c >> 2) & 1);
            const double w = (o.x ? f.x : 1 - f.x) * (o.y ? f.y : 1 - f.y) * (o.z ? f.z : 1 - f.z);
            sum += w * v[volume.index(i.x + o.x, i.y + o.y, i.z + o.z)];
        }
        return sum;
    };
    const glm::dvec3 e(ray.entry_voxel), d(ray.direction_voxel);
    const double length = ray.length_mm;
    std::vector<double> cuts = {0.0, length};
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0.0) continue;
        const double lo = std::min(e[a], e[a] + length * d[a]), hi = std::max(e[a], e[a] + length * d[a]);
        for (double plane = std::ceil(lo); plane <= hi; plane += 1.0) {
            const double t = (plane - e[a]) / d[a];
            if (t > 0.0 && t < length) cuts.push_back(t);
        }
    }
    std::sort(cuts.begin(), cuts.end());
    double integral = 0.0;
    const double g = 0.5 / std::sqrt(3.0);
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double a = cuts[k], b = cuts[k + 1], h = b - a, m = 0.5 * (a + b);
        integral += 0.5 * h * (value(e + (m - g * h) * d) + value(e + (m + g * h) * d));
    }
    return integral;
}

}  // namespace

// Smooth integrand: Marschner-Lobb, trilinear.  The midpoint rule is second order (accuracy.md
// section 3 table); the reference is the exact integral of the same trilinear interpolant.
TEST(Ch02Order, MidpointRuleIsSecondOrderOnASmoothIntegrand) {
    const View view{48, 30.0, 20.0, 1.0};
    const Camera camera = phantom_camera(view);
    const Volume volume = make_builtin_volume("marschner-lobb:41");
    std::vector<double> steps = {4.0, 2.0, 1.0, 0.5}, errors;
    for (double step : steps) {
        const Image image = render_exr(kProgram, with(view_args(view), {"--volume", "marschner-lobb:41", "--ray",
                                       "average", "--window", "0,1", "--step", std::to_string(step)}), "order_ml");
        double sum = 0.0;
        int count = 0;
        for (int y = 0; y < view.size; ++y)
            for (int x = 0; x < view.size; ++x) {
                const VoxelRay ray = voxel_ray(volume, camera.ray_through_pixel(x, y));
                if (!ray.hit || ray.length_mm < 20.0f) continue;
                const double exact = trilinear_integral(volume, ray) / ray.length_mm;
                sum += std::abs(double(image.at(x, y).r) - exact);
                ++count;
            }
        errors.push_back(sum / count);
        std::printf("step %.2f mm: mean |error| %.3g\n", step, sum / count);
    }
    const double order = fitted_order(steps, errors);
    std::printf("fitted order %.2f\n", order);
    EXPECT_GT(order, 1.7);
    EXPECT_LT(order, 2.4);
}

// Discontinuous integrand: box:65 with nearest reconstruction is exactly the indicator of an
// axis-aligned box (the voxels valued 1, each reaching half a voxel beyond its centre).  Uniform
// steps across a jump are first order (accuracy.md section 3 table).
TEST(Ch02Order, MidpointRuleIsFirstOrderAcrossAJump) {
    const View view{48, 30.0, 20.0, 1.0};
    const Camera camera = phantom_camera(view);
    const Volume volume = make_builtin_volume("box:65");
    // The nearest-neighbour box: voxels i_lo..i_hi along each axis hold 1.
    int i_lo = -1, i_hi = -1;
    for (int i = 0; i < volume.dims.x; ++i)
        if (volume.value(i, 32, 32) == 1.0f) { if (i_lo < 0) i_lo = i; i_hi = i; }
    ASSERT_GE(i_lo, 0);
    const double spacing = volume.spacing_mm.x;
    const glm::dvec3 nearest_lo((i_lo - 0.5) * spacing), nearest_hi((i_hi + 0.5) * spacing);
    std::vector<double> steps = {8.0, 4.0, 2.0, 1.0}, errors;
    for (double step : steps) {
        const Image image = render_exr(kProgram, with(view_args(view), {"--volume", "box:65", "--interp", "nearest",
                                       "--ray", "average", "--window", "0,1", "--step", std::to_string(step)}), "order_box");
        double sum = 0.0;
        int count = 0;
        for (int y = 0; y < view.size; ++y)
            for (int x = 0; x < view.size; ++x) {
                const Ray world_ray = camera.ray_through_pixel(x, y);
                const VoxelRay ray = voxel_ray(volume, world_ray);
                double b0, b1;
                if (!ray.hit || !box_interval(world_ray, nearest_lo, nearest_hi, b0, b1)) continue;
                const double t_near = ray.t_near_mm, t_far = t_near + ray.length_mm;
                const double inside = std::max(0.0, std::min(b1, t_far) - std::max(b0, t_near));
                const double exact = inside / ray.length_mm;
                sum += std::abs(double(image.at(x, y).r) - exact);
                ++count;
            }
        errors.push_back(sum / count);
        std::printf("step %.2f mm: mean |error| %.3g\n", step, sum / count);
    }
    const double order = fitted_order(steps, errors);
    std::printf("fitted order %.2f\n", order);
    EXPECT_GT(order, 0.7);
    EXPECT_LT(order, 1.3);
}

// ---- reconstruction: trilinear against nearest on Marschner-Lobb (accuracy.md section 1) --------
// The program samples through VoxelGrid (common/sampler.h); here its two filters are held to the
// reference table of point errors on the 41^3 grid.  (Through whole images the picture is less
// simple: docs/02, "Reconstruction", measures the MIP and the average, where trilinear's
// smoothing of the rings costs more than nearest's staircase.)
TEST(Ch02Reconstruction, TrilinearHalvesTheMarschnerLobbError) {
    const Volume volume = make_builtin_volume("marschner-lobb:41");
    const VoxelGrid<float> grid(volume, volume.voxels<float>());
    std::mt19937 random(12345);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    double max_linear = 0, max_nearest = 0, sq_linear = 0, sq_nearest = 0;
    const int points = 100000;
    for (int i = 0; i < points; ++i) {
        const glm::dvec3 u(uniform(random), uniform(random), uniform(random));
        const glm::vec3 p(phantom_world_from_unit(u) / volume.spacing_mm);   // voxel coordinates
        const double exact = marschner_lobb_value(u);
        const double e_linear = std::abs(grid.linear(p) - exact), e_nearest = std::abs(grid.nearest(p) - exact);
        max_linear = std::max(max_linear, e_linear);
        max_nearest = std::max(max_nearest, e_nearest);
        sq_linear += e_linear * e_linear;
        sq_nearest += e_nearest * e_nearest;
    }
    const double rms_linear = std::sqrt(sq_linear / points), rms_nearest = std::sqrt(sq_nearest / points);
    std::printf("max %.4f / %.4f, rms %.4f / %.4f (linear / nearest)\n", max_linear, max_nearest, rms_linear, rms_nearest);
    // accuracy.md section 1: max 0.088 / 0.174, RMS 0.035 / 0.050 ("about 5% noise").
    EXPECT_NEAR(max_linear, 0.088, 0.088 * 0.08);
    EXPECT_NEAR(max_nearest, 0.174, 0.174 * 0.08);
    EXPECT_NEAR(rms_linear, 0.035, 0.035 * 0.05);
    EXPECT_NEAR(rms_nearest, 0.050, 0.050 * 0.05);
}

// ---- a feature thinner than the step -------------------------------------------------------------
// A slab one voxel (1 mm) thick, seen obliquely: with 4 mm steps most rays step over it, with
// 0.5 mm steps every ray that crosses it finds it (accuracy.md section 3: sampled MIP converges
// from below and misses thin features).
TEST(Ch02Sampling, ThinSlabIsMissedAtCoarseStepsAndFoundAtFineOnes) {
    Volume slab = make_volume("thin slab", glm::ivec3(64), glm::dvec3(1.0), VoxelType::float32);
    for (int k = 0; k < 64; ++k)
        for (int i = 0; i < 64; ++i) slab.voxels<float>()[slab.index(i, 32, k)] = 1.0f;
    slab.update_value_range();
    const std::string path = test_output_path("thin_slab.nrrd");
    write_nrrd(slab, path);
    const View view{48, 30.0, 20.0, 1.0};
    const Camera camera = orbit_camera(glm::dvec3(0.0), glm::dvec3(63.0), view.azimuth, view.elevation, 30.0,
                                       view.size, view.size, view.distance);
    // The rays that cross the slab's whole thickness (y from 31.5 to 32.5 voxels) inside the box.
    std::vector<bool> crosses(std::size_t(view.size * view.size), false);
    int crossing = 0;
    for (int y = 0; y < view.size; ++y)
        for (int x = 0; x < view.size; ++x) {
            const VoxelRay ray = voxel_ray(slab, camera.ray_through_pixel(x, y));
            const float y0 = ray.entry_voxel.y, y1 = y0 + ray.length_mm * ray.direction_voxel.y;
            const bool c = ray.hit && std::min(y0, y1) < 31.5f && std::max(y0, y1) > 32.5f;
            crosses[std::size_t(y * view.size + x)] = c;
            crossing += c;
        }
    ASSERT_GT(crossing, view.size * view.size / 4);
    auto found_fraction = [&](const char* step) {
        const Image image = render_exr(kProgram, with(view_args(view), {"--volume", path, "--ray", "max",
                                                                        "--window", "0,1", "--step", step}), "thin");
        int found = 0;
        for (std::size_t i = 0; i < crosses.size(); ++i) found += crosses[i] && image.rgba[i].r >= 0.5f;
        return double(found) / crossing;
    };
    const double coarse = found_fraction("4"), fine = found_fraction("0.5");
    std::printf("slab found by %.1f%% of the rays crossing it at 4 mm steps, %.1f%% at 0.5 mm\n", 100 * coarse,
                100 * fine);
    EXPECT_LT(coarse, 0.5);
    EXPECT_EQ(fine, 1.0);
    std::filesystem::remove(path);
}

// ---- the camera inside the box -------------------------------------------------------------------
// The eye 67 mm from the centre of sphere:64, inside the sphere, looking at the centre: marching
// starts at the eye (t = 0), not at the box face behind it, so the average is over [0, t_far].
TEST(Ch02Sampling, CameraInsideTheBoxMarchesFromTheEye) {
    const View view{48, 30.0, 20.0, 0.1};
    const Camera camera = phantom_camera(view);
    const Image image = render_exr(kProgram, with(view_args(view), {"--volume", "sphere:64", "--ray", "average",
                                                                    "--window", "0,1"}), "inside");
    double error = 0.0, naive_error = 0.0;
    for (int y = 0; y < view.size; ++y)
        for (int x = 0; x < view.size; ++x) {
            const Ray ray = camera.ray_through_pixel(x, y);
            double t0, t1;
            ASSERT_TRUE(box_interval(ray, glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), t0, t1));
            ASSERT_EQ(t0, 0.0);
            const double exact = exact_integral("sphere", ray, 0.0, t1) / t1;
            // The naive start: where the whole line enters the box, behind the eye.
            Ray backwards = ray;
            backwards.direction = -ray.direction;
            double b0, b1;
            box_interval(backwards, glm::dvec3(0.0), glm::dvec3(kPhantomBoxMm), b0, b1);
            const double naive = exact_integral("sphere", ray, -b1, t1) / (t1 + b1);
            error = std::max(error, std::abs(double(image.at(x, y).r) - exact));
            naive_error = std::max(naive_error, std::abs(double(image.at(x, y).r) - naive));
        }
    std::printf("max error %.4f; against the naive start %.4f\n", error, naive_error);
    EXPECT_LT(error, 0.02);       // the blurred surface, ~1 voxel of ~110 mm
    EXPECT_GT(naive_error, 0.1);
}

// ---- grazing rays --------------------------------------------------------------------------------
TEST(Ch02Sampling, ZeroLengthRayTakesNoSample) {
    VoxelRay ray;
    ray.hit = true;
    ray.length_mm = 0.0f;
    int visits = 0;
    march(ray, 0.5f, [&](glm::vec3, float) { ++visits; return true; });
    EXPECT_EQ(visits, 0);
    ray.length_mm = 1e-6f;   // shorter than any step: one residual sample of its own length
    float length = 0.0f;
    march(ray, 0.5f, [&](glm::vec3, float l) { ++visits; length = l; return true; });
    EXPECT_EQ(visits, 1);
    EXPECT_EQ(length, 1e-6f);
}

// The camera level with the top face (z = 200 mm): rays near the horizon row graze it with
// lengths down to zero.  No ray function may give NaN or infinity there.
TEST(Ch02Sampling, GrazingRaysGiveNoNaN) {
    const double d = std::sqrt(3.0) * 100.0 / std::sin(glm::radians(15.0));
    View view{64, 35.0, glm::degrees(std::asin(100.0 / d)), 1.0};
    for (const char* ray : {"max", "min", "average", "first-hit"}) {
        const Image image = render_exr(kProgram, with(view_args(view), {"--volume", "box:33", "--ray", ray}), "graze");
        for (const glm::vec4& p : image.rgba)
            for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c])) << ray;
    }
}

// ---- the MIP shortcut ----------------------------------------------------------------------------
// Skipping the samples whose cell's largest voxel cannot beat the maximum so far (docs/02, eq. 8)
// changes no pixel, not even in the last bit: on the CT, a phantom and Marschner-Lobb, both
// reconstructions.
TEST(Ch02Mip, SkippingCellsThatCannotWinLeavesTheImageBitIdentical) {
    std::vector<std::vector<std::string>> volumes = {{"--volume", "shepp-logan:64"}, {"--volume", "marschner-lobb:41"}};
    if (std::filesystem::exists(VR_CRANIUM_PATH)) volumes.push_back({"--volume", VR_CRANIUM_PATH});
    for (const auto& volume : volumes)
        for (const char* interp : {"linear", "nearest"}) {
            const std::vector<std::string> args = with(with(view_args(View{64, 20.0, 10.0, 1.0}), volume),
                                                       {"--ray", "max", "--interp", interp});
            const Image skipped = render_exr(kProgram, args, "mip_skip");
            const Image every = render_exr(kProgram, with(args, {"--no-skip"}), "mip_noskip");
            EXPECT_EQ(0, std::memcmp(skipped.rgba.data(), every.rgba.data(), skipped.rgba.size() * sizeof(glm::vec4)))
                << volume[1] << " " << interp;
        }
}

// ---- determinism ---------------------------------------------------------------------------------
TEST(Ch02Threads, ImageIsBitIdenticalForAnyThreadCount) {
    for (const char* ray : {"max", "average", "first-hit"}) {
        std::vector<Image> images;
        for (const char* threads : {"1", "2", "7"})
            images.push_back(render_exr(kProgram, {"--volume", "shepp-logan:64", "--width", "64", "--height", "48",
                                                   "--ray", ray, "--threads", threads}, "threads"));
        for (std::size_t i = 1; i < images.size(); ++i)
            EXPECT_EQ(0, std::memcmp(images[0].rgba.data(), images[i].rgba.data(),
                                     images[0].rgba.size() * sizeof(glm::vec4))) << ray;
    }
}

// ---- named quality levels (pitfalls.md 14) ---------------------------------------------------------
// Without --step, --quality draft, standard (the default) and fine take a step of 1, 1/2 and 1/4
// of the smallest voxel spacing: the images of those steps given in mm, bit for bit.
// aniso-sphere:33's smallest spacing is x's, 200/32 = 6.25 mm (its z spacing is larger).
TEST(Ch02Step, QualityLevelsAreSharesOfTheSmallestSpacing) {
    const std::vector<std::string> view = {"--volume", "aniso-sphere:33", "--width", "48", "--height", "40",
                                           "--azimuth", "30", "--elevation", "20", "--ray", "average", "--window", "0,1"};
    auto same = [](const Image& a, const Image& b) {
        return a.rgba.size() == b.rgba.size() &&
               std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(glm::vec4)) == 0;
    };
    const Image by_default = render_exr(kProgram, view, "quality_default");
    EXPECT_TRUE(same(by_default, render_exr(kProgram, with(view, {"--quality", "standard"}), "quality_standard")));
    EXPECT_TRUE(same(by_default, render_exr(kProgram, with(view, {"--step", "3.125"}), "step_half")));
    EXPECT_TRUE(same(render_exr(kProgram, with(view, {"--quality", "draft"}), "quality_draft"),
                     render_exr(kProgram, with(view, {"--step", "6.25"}), "step_whole")));
    const Image fine = render_exr(kProgram, with(view, {"--quality", "fine"}), "quality_fine");
    EXPECT_TRUE(same(fine, render_exr(kProgram, with(view, {"--step", "1.5625"}), "step_quarter")));
    EXPECT_FALSE(same(fine, by_default)) << "a finer step should change the picture";
}

TEST(Ch02Errors, QualityWithStepOrUnknownIsOneLineAndWritesNoImage) {
    const std::string out = test_output_path("bad_quality.png");
    for (const std::vector<std::string>& bad : {std::vector<std::string>{"--quality", "fine", "--step", "1"},
                                                std::vector<std::string>{"--quality", "best"}}) {
        const ProgramResult result = run_program(kProgram, with({"--volume", "sphere:8", "--out", out}, bad));
        EXPECT_NE(result.exit_code, 0);
        EXPECT_NE(result.output.find("--quality"), std::string::npos) << result.output;
        EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}

// ---- bad options ---------------------------------------------------------------------------------
TEST(Ch02Errors, BadWindowIsOneLineAndWritesNoImage) {
    const std::string out = test_output_path("bad_window.png");
    const ProgramResult result = run_program(kProgram, {"--volume", "sphere:8", "--window", "5,1", "--out", out});
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.output.find("--window"), std::string::npos) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(std::filesystem::exists(out));
}
