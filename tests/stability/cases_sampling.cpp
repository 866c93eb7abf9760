// Stability cases about sampling along the ray: a thin feature at a coarse step, wood grain
// without jitter, jitter seeded from the clock, a sharp transfer function at a big step, opacity
// that changes with the step.
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "camera.h"
#include "cli.h"
#include "ground_truth.h"
#include "jitter.h"
#include "phantoms.h"
#include "preintegration.h"
#include "ray_march.h"
#include "ring_energy.h"
#include "sampler.h"
#include "stability_cases.h"
#include "transfer_function.h"

namespace {

// The phantom box [0, 200]^3 mm as a 3^3 grid 100 mm apart: voxel coordinates p are mm / 100,
// for cases that evaluate an analytic function rather than a sampled one.
Volume phantom_box() { return make_volume("box", {3, 3, 3}, {100.0, 100.0, 100.0}, VoxelType::uint8); }
glm::dvec3 unit_of_voxel(glm::vec3 p) { return glm::dvec3(p) - 1.0; }   // phantom units

// ---- a thin feature at a coarse step -------------------------------------------------------------
// Shepp-Logan's ellipsoid 9 is 0.04 units (4 mm) thick in z (accuracy.md section 3): a sampled MIP
// along z sees it only where a sample lands in it.  The project's default step is half the
// smallest voxel spacing (resolve_step_mm without --step: 0.39 mm for shepp-logan:256's grid,
// pitfalls.md 14); the naive default is a fixed budget of 128 steps along the box diagonal
// (2.7 mm here).
// Error: the fraction of rays with a chord of at least 1 mm through it whose MIP misses it.
double thin_feature_missed(bool fix) {
    const Volume box = phantom_box();
    const Ellipsoid& e9 = shepp_logan_ellipsoids()[8];
    const Volume spacing_256 = make_volume("shepp-logan:256's spacing", {2, 2, 2}, glm::dvec3(200.0 / 255.0), VoxelType::uint8);
    const float step = fix ? resolve_step_mm(CommonOptions{}, spacing_256) : float(200.0 * std::sqrt(3.0) / 128.0);
    int rays = 0, missed = 0;
    for (int j = -20; j <= 20; ++j)
        for (int i = -20; i <= 20; ++i) {
            const glm::dvec3 u(i * 0.0012, -0.606 + j * 0.0012, -1.2);   // below the box, looking +z
            const Ray ray{phantom_world_from_unit(u), {0.0, 0.0, 1.0}};
            const auto chord = ellipsoid_chord(e9, ray);
            if (!chord || chord->t_out - chord->t_in < 1.0) continue;
            ++rays;
            bool seen = false;
            march(voxel_ray(box, ray), step, [&](glm::vec3 p, float) {
                const glm::dvec3 q = (e9.R * unit_of_voxel(p) - e9.centre) / e9.semi;
                seen = seen || glm::dot(q, q) <= 1.0;
                return !seen;
            });
            missed += !seen;
        }
    return rays ? double(missed) / rays : 1.0;
}

// ---- wood grain ------------------------------------------------------------------------------------
// A translucent spherical shell 60 <= r <= 64 mm, seen along its axis through the box's front
// face at a 3 mm step.  Without jitter every ray samples at the same distances from the face, so a
// pixel's error depends only on where the shell falls between two samples, the same for every
// pixel at the same distance from the image centre: the error draws concentric rings
// (pitfalls.md 1).  With jitter the error is as large but is noise.  Error ("ring energy"): the
// alpha error against the exact shell integral (chords of two spheres) averaged over each
// one-pixel annulus about the image centre, RMS over the annuli (weighted by their pixels).
// Rings survive the annulus average; noise averages out.
struct Shell {
    static constexpr double r_in = 60.0, r_out = 64.0, tau = 0.1;   // mm, mm, extinction per mm
    static constexpr float step_mm = 3.0f;
    Volume box = phantom_box();
    // A narrow view from close by, so that the shell fills most of the image.
    Camera camera(int side) const {
        return orbit_camera(box.bounds_min_mm(), box.bounds_max_mm(), 0.0, 0.0, 10.0, side, side, 0.6);
    }
    // The shell's alpha along `ray`, its samples at fraction `offset` of each step.
    double alpha(const Ray& ray, float offset) const {
        double transmittance = 1.0;
        march_with_offset(voxel_ray(box, ray), step_mm, offset, [&](glm::vec3 p, float length) {
            const double r = glm::length(unit_of_voxel(p)) * kPhantomMmPerUnit;
            if (r >= r_in && r <= r_out) transmittance *= std::exp(-tau * length);
            return true;
        });
        return 1.0 - transmittance;
    }
};

double wood_grain_ring_energy(bool fix) {
    constexpr int side = 128;
    const Shell shell;
    const Camera camera = shell.camera(side);
    const glm::dvec3 centre(100.0);
    auto chord = [&](const Ray& ray, double r) {   // length of the ray inside the sphere of radius r
        const glm::dvec3 to_centre = centre - ray.origin;
        const double along = glm::dot(to_centre, ray.direction);
        const double miss2 = glm::dot(to_centre, to_centre) - along * along;
        return miss2 < r * r ? 2.0 * std::sqrt(r * r - miss2) : 0.0;
    };
    RingEnergy rings{side};
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            const Ray ray = camera.ray_through_pixel(x, y);
            if (!(chord(ray, Shell::r_in) > 0.0)) continue;   // through both walls of the shell only
            const double shell_mm = chord(ray, Shell::r_out) - chord(ray, Shell::r_in);
            const double error = shell.alpha(ray, fix ? pixel_jitter(x, y) : 0.5f) - (1.0 - std::exp(-Shell::tau * shell_mm));
            rings.add(x, y, error);
        }
    return rings.value();
}

// ---- jitter seeded from the clock -------------------------------------------------------------------
// pitfalls.md 2: a jitter drawn from a random generator seeded by the time makes every run a
// different picture, and no golden image can hold.  The project's offset is a hash of the pixel
// (common/jitter.h).  The wood-grain shell above, rendered twice at 64 x 64; naive: each render's
// offsets drawn from a std::mt19937 seeded by the steady clock's nanoseconds (a render takes about
// a millisecond, so the two seeds differ).
// Error: the largest |alpha, first render - alpha, second render| over the pixels.
double jitter_run_to_run_difference(bool fix) {
    constexpr int side = 64;
    const Shell shell;
    const Camera camera = shell.camera(side);
    auto render = [&]() {
        std::mt19937 clock_seeded;
        if (!fix) clock_seeded.seed(unsigned(std::chrono::steady_clock::now().time_since_epoch().count()));
        std::uniform_real_distribution<float> unit(0.0f, 1.0f);
        std::vector<double> alpha;
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x)
                alpha.push_back(shell.alpha(camera.ray_through_pixel(x, y), fix ? pixel_jitter(x, y) : unit(clock_seeded)));
        return alpha;
    };
    const std::vector<double> first = render();
    const std::vector<double> second = render();
    double worst = 0.0;
    for (std::size_t n = 0; n < first.size(); ++n) worst = std::max(worst, std::fabs(first[n] - second[n]));
    return worst;
}

// ---- a sharp transfer function at a big step --------------------------------------------------------
// The value rises linearly along the ray (1/255 per mm); the transfer function is a box 11/255
// wide, an 11 mm shell along the ray, of 0.12 opacity per mm.  At a 16 mm step post-classification
// lands in the shell once or not at all; pre-integration integrates the transfer function
// between the samples (accuracy.md section 4).  Error: the largest |alpha - exact| over 16 offsets
// of the sample grid.
double sharp_tf_error(bool fix) {
    Volume volume = make_volume("ramp", {256, 3, 3}, {1.0, 1.0, 1.0}, VoxelType::float32);
    float* voxels = volume.voxels<float>();
    for (std::size_t n = 0; n < volume.voxel_count(); ++n) voxels[n] = float(n % 256) / 255.0f;
    volume.update_value_range();
    const VoxelGrid<float> grid(volume, volume.voxels<float>());
    TransferFunction tf;
    tf.name = "box";
    tf.opacity = {{99.5f / 255, 0.0f}, {99.5f / 255, 0.12f}, {110.5f / 255, 0.12f}, {110.5f / 255, 0.0f}};
    tf.colour = {{0.0f, glm::vec3(1.0f)}};
    const double exact = 1.0 - std::pow(0.88, 11.0);
    const float step = 16.0f;
    const VoxelRay ray = voxel_ray(volume, {{-10.0, 1.0, 1.0}, {1.0, 0.0, 0.0}});
    const TransferTable post(tf, step, 0.0f, 1.0f);
    const PreIntegrationTable pre(tf, step, 0.0f, 1.0f, 256);
    double worst = 0.0;
    for (int n = 0; n < 16; ++n) {
        const float offset = (float(n) + 0.5f) / 16.0f;
        float alpha = 0.0f;
        if (fix) {
            float s_front = grid.linear(ray.entry_voxel);
            march_segments(ray, step, offset, [&](glm::vec3 p, float length) {
                const float s_back = grid.linear(p);
                alpha += (1.0f - alpha) * pre.lookup(s_front, s_back, length).a;
                s_front = s_back;
                return true;
            });
        } else {
            march_with_offset(ray, step, offset, [&](glm::vec3 p, float length) {
                const float a = length == step ? post.lookup(grid.linear(p)).a
                                               : corrected_opacity(tf.opacity_at(grid.linear(p)), length, 1.0f);
                alpha += (1.0f - alpha) * a;
                return true;
            });
        }
        worst = std::max(worst, std::fabs(alpha - exact));
    }
    return worst;
}

// ---- opacity against step size ------------------------------------------------------------------
// A homogeneous medium of 0.05 opacity per mm, 50 mm thick, composited at 0.25 mm and at 2 mm.
// Without opacity correction each sample adds 0.05 whatever its length (pitfalls.md 3); with it,
// alpha_s = 1 - (1 - alpha)^(s / 1 mm).  Error: |alpha(0.25 mm) - alpha(2 mm)|.
double opacity_step_dependence(bool fix) {
    Volume volume = make_volume("slab", {51, 3, 3}, {1.0, 1.0, 1.0}, VoxelType::uint8);
    std::fill(volume.bytes.begin(), volume.bytes.end(), std::uint8_t(1));
    volume.update_value_range();
    TransferFunction tf;
    tf.name = "constant";
    tf.opacity = {{0.0f, 0.05f}};
    tf.colour = {{0.0f, glm::vec3(1.0f)}};
    const VoxelRay ray = voxel_ray(volume, {{-5.0, 1.0, 1.0}, {1.0, 0.0, 0.0}});
    auto alpha_at = [&](float step) {
        const TransferTable table(tf, step, 0.0f, 2.0f, 256, fix);
        float alpha = 0.0f;
        march(ray, step, [&](glm::vec3, float length) {
            const float a = length == step ? table.lookup(1.0f).a
                                           : (fix ? corrected_opacity(0.05f, length, 1.0f) : 0.05f);
            alpha += (1.0f - alpha) * a;
            return true;
        });
        return alpha;
    };
    return std::fabs(alpha_at(0.25f) - alpha_at(2.0f));
}

}  // namespace

std::vector<StabilityCase> sampling_cases() {
    return {
        {"ThinFeatureCoarseStep", "fraction of rays missing Shepp-Logan ellipsoid 9 (chord >= 1 mm) in a MIP",
         0.0, thin_feature_missed},
        {"WoodGrainWithoutJitter", "ring energy: RMS of annulus-mean alpha error, shell at a 3 mm step", 0.02,
         wood_grain_ring_energy},
        {"JitterSeededFromTheClock", "largest |alpha, run 1 - alpha, run 2|, jittered shell at a 3 mm step", 0.0,
         jitter_run_to_run_difference},
        {"SharpTransferFunctionBigStep", "largest alpha error over 16 grid offsets, 11 mm shell, 16 mm step",
         0.01, sharp_tf_error},
        {"OpacityAgainstStep", "|alpha at 0.25 mm - alpha at 2 mm|, 50 mm homogeneous slab", 1e-4,
         opacity_step_dependence},
    };
}
