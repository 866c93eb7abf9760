// Stability cases about compositing and shading: the order of "over", the early-termination
// bound, zero gradients, two gradient estimators, the Shepp-Logan phantom's float sum below zero,
// and empty-space skipping that forgets the voxels across a cell's faces.
#include <cmath>
#include <random>
#include <vector>

#include "camera.h"
#include "macro_cells.h"
#include "phantoms.h"
#include "ray_march.h"
#include "sampler.h"
#include "shading.h"
#include "stability_cases.h"
#include "transfer_function.h"

namespace {

struct Sample {
    glm::vec3 colour;   // not premultiplied
    float alpha;        // of its step
};

std::vector<std::vector<Sample>> random_rays(int rays, int samples, float max_alpha, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<std::vector<Sample>> out(static_cast<std::size_t>(rays),
                                         std::vector<Sample>(static_cast<std::size_t>(samples)));
    for (auto& ray : out)
        for (Sample& s : ray) s = {{u(rng), u(rng), u(rng)}, max_alpha * u(rng)};
    return out;
}

// Back to front: C <- alpha c + (1 - alpha) C, from the last sample to the first (docs/03).
glm::vec4 back_to_front(const std::vector<Sample>& ray) {
    glm::vec4 c(0.0f);
    for (auto s = ray.rbegin(); s != ray.rend(); ++s) c = glm::vec4(s->alpha * s->colour, s->alpha) + (1.0f - s->alpha) * c;
    return c;
}

// ---- the compositing order ----------------------------------------------------------------------
// Two public raycasters compute C = a c + (1 - a) A C front to back, compositing each deeper
// sample as if it lay in front (pitfalls.md, "Compositing order").  The right update is
// C += (1 - A) a c, A += (1 - A) a.  Error: the largest |front-to-back - back-to-front|.
double compositing_order_error(bool fix) {
    double worst = 0.0;
    for (const auto& ray : random_rays(200, 40, 0.5f, 21u)) {
        glm::vec3 c(0.0f);
        float a = 0.0f;
        for (const Sample& s : ray) {
            if (fix) c += (1.0f - a) * s.alpha * s.colour;
            else c = s.alpha * s.colour + (1.0f - s.alpha) * a * c;
            a += (1.0f - a) * s.alpha;
        }
        const glm::vec4 reference = back_to_front(ray);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::fabs(c[k] - reference[k])));
        worst = std::max(worst, double(std::fabs(a - reference.a)));
    }
    return worst;
}

// ---- the early-termination bound ---------------------------------------------------------------
// Stopping when A >= 1 - eps leaves at most eps c_max of colour and eps of alpha unaccounted
// (accuracy.md section 6).  The fix stops at 1 - eps with eps = 1e-3, 1e-4 and 0 (0 must be bit
// for bit the full ray); the naive cut-off is the fixed A >= 0.95 of many tutorial raycasters,
// used where 1e-3 was asked for.  Error: the worst (error / (eps c_max)) over rays and eps
// (1e9 where eps = 0 is not bit-identical); the bound is 1.
double early_termination_ratio(bool fix) {
    double worst = 0.0;
    for (float eps : {1e-3f, 1e-4f, 0.0f}) {
        const float stop_at = fix ? 1.0f - eps : 0.95f;
        for (const auto& ray : random_rays(300, 400, 0.15f, 22u)) {
            glm::vec4 full(0.0f), early(0.0f);
            bool stopped = false;
            float c_max_after = 0.0f;   // the largest colour the early ray did not composite
            for (const Sample& s : ray) {
                const glm::vec4 premultiplied(s.alpha * s.colour, s.alpha);
                full += (1.0f - full.a) * premultiplied;
                if (stopped) { c_max_after = std::max({c_max_after, s.colour.r, s.colour.g, s.colour.b}); continue; }
                early += (1.0f - early.a) * premultiplied;
                stopped = early.a >= stop_at;
            }
            if (eps == 0.0f) {
                if (early != full) worst = 1e9;
                continue;
            }
            const float bound = eps * std::max(c_max_after, 1e-6f);
            for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::fabs(full[k] - early[k]) / bound));
            worst = std::max(worst, double(std::fabs(full.a - early.a) / eps));
        }
    }
    return worst;
}

// ---- zero gradients ------------------------------------------------------------------------------
// box:24 (a cube of 1 in 0) composited with shading; inside the cube and outside it the gradient
// is exactly 0.  The naive normal g / |g| is 0 / 0 = NaN there (pitfalls.md 12), and NaN spreads
// through "over" into the pixel; the project gates shading by |g| (common/shading.h).
// Error: the fraction of pixels that are not finite numbers in [0, 1].
double zero_gradient_bad_pixels(bool fix) {
    const Volume volume = make_builtin_volume("box:24");
    const VoxelGrid<float> grid(volume, volume.voxels<float>());
    TransferFunction tf;
    tf.name = "cube";
    tf.opacity = {{0.0f, 0.0f}, {0.4f, 0.0f}, {0.6f, 0.03f}};
    tf.colour = {{0.0f, glm::vec3(0.9f, 0.7f, 0.5f)}};
    const float step = 2.0f;
    const TransferTable table(tf, step, 0.0f, 1.0f);
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), 30.0, 20.0, 30.0, 32, 32);
    const ShadingSettings shading;
    int bad = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const Ray ray = camera.ray_through_pixel(x, y);
            glm::vec4 pixel(0.0f);
            march(voxel_ray(volume, ray), step, [&](glm::vec3 p, float) {
                const float value = grid.linear(p);
                const float alpha = table.lookup(value).a;
                if (alpha <= 0.0f) return true;
                const glm::vec3 g = gradient_per_mm(grid, p, Interpolation::linear, glm::vec3(volume.spacing_mm));
                const glm::vec3 view = glm::vec3(ray.direction), rgb = tf.colour_at(value);
                glm::vec3 lit;
                if (fix) {
                    lit = shade_headlight(rgb, g, view, shading);
                } else {
                    const float n_dot_l = std::fabs(glm::dot(glm::normalize(g), view));
                    lit = rgb * (shading.ambient + shading.diffuse * n_dot_l) +
                          glm::vec3(shading.specular * std::pow(n_dot_l, shading.shininess));
                }
                pixel += (1.0f - pixel.a) * glm::vec4(alpha * lit, alpha);
                return true;
            });
            bool good = true;
            for (int k = 0; k < 4; ++k) good = good && std::isfinite(pixel[k]) && pixel[k] >= 0.0f && pixel[k] <= 1.0f;
            bad += !good;
        }
    return bad / (32.0 * 32.0);
}

// ---- comparing gradient estimators ------------------------------------------------------------------
// pitfalls.md 12 asks to compare estimators.  The project's gradient is the central difference of
// the trilinear field one voxel either side (common/shading.h, eq. 2), second order; the forward
// difference to one voxel ahead, the naive one, is first order: on a curved surface of radius r
// its normal leans by about h / (2 r).  The field is the distance from the centre of a 64^3 grid
// of 1 mm voxels, so the true normal is radial; normals at 2000 random points on the sphere
// r = 12 mm.  Error: the mean angle between estimated and true normal, degrees.
double gradient_estimator_angle(bool fix) {
    constexpr int n = 64;
    Volume volume = make_volume("distance", {n, n, n}, {1.0, 1.0, 1.0}, VoxelType::float32);
    const glm::dvec3 centre(31.3, 31.6, 31.1);   // off the grid's nodes
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) volume.voxels<float>()[volume.index(i, j, k)] = float(glm::length(glm::dvec3(i, j, k) - centre));
    volume.update_value_range();
    const VoxelGrid<float> grid(volume, volume.voxels<float>());
    std::mt19937 rng(41u);
    std::normal_distribution<double> gauss(0.0, 1.0);
    double sum_deg = 0.0;
    constexpr int points = 2000;
    for (int m = 0; m < points; ++m) {
        const glm::dvec3 normal = glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng)));
        const glm::vec3 p = glm::vec3(centre + 12.0 * normal);
        glm::vec3 g;
        if (fix) {
            g = gradient_per_mm(grid, p, Interpolation::linear, glm::vec3(1.0f));
        } else {
            for (int axis = 0; axis < 3; ++axis) {
                glm::vec3 ahead = p;
                ahead[axis] += 1.0f;
                g[axis] = grid.linear(ahead) - grid.linear(p);
            }
        }
        const double cosine = glm::dot(glm::dvec3(glm::normalize(g)), normal);
        sum_deg += std::acos(std::min(1.0, cosine)) * 180.0 / M_PI;
    }
    return sum_deg / points;
}

// ---- the Shepp-Logan float flip ----------------------------------------------------------------
// In the ventricles the phantom is 1 - 0.8 - 0.2 = 0, which float sums to -1.49e-8 (accuracy.md
// section 2): a transfer function or a classification at 0 flips there.  The project sums in
// integer tenths (phantoms.h).  Error: the number of nodes of a 48^3 grid with a negative value
// (the phantom has none).
double shepp_logan_negative_nodes(bool fix) {
    int negative = 0;
    constexpr int n = 48;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const glm::dvec3 u(-1.0 + 2.0 * i / (n - 1), -1.0 + 2.0 * j / (n - 1), -1.0 + 2.0 * k / (n - 1));
                const double value = fix ? shepp_logan_value(u) : double(shepp_logan_value_naive_float(u));
                negative += value < 0.0;
            }
    return negative;
}

// ---- empty-space skipping without the border -----------------------------------------------------
// Chapter 06 skips a macro cell when the transfer function is zero over its value range.  A
// sample near the cell's far face interpolates the next layer of voxels too, so the range must
// include that border (common/macro_cells.h, step 1).  The naive range covers the cell's own
// voxels only; a bright voxel just across a face is then missed by the samples next to it.
// Error: the largest |skipping - plain| over the rays of a 48^2 image of sparse bright voxels.
double skipping_without_border_error(bool fix) {
    Volume volume = make_volume("dots", {33, 33, 33}, {1.0, 1.0, 1.0}, VoxelType::uint8);
    std::mt19937 rng(31u);
    for (int n = 0; n < 60; ++n) volume.bytes[rng() % volume.voxel_count()] = 255;
    volume.update_value_range();
    const VoxelGrid<std::uint8_t> grid(volume, volume.voxels<std::uint8_t>());
    TransferFunction tf;
    tf.name = "bright";
    tf.opacity = {{0.0f, 0.0f}, {100.0f, 0.0f}, {255.0f, 0.5f}};
    tf.colour = {{0.0f, glm::vec3(1.0f)}};
    const float step = 0.5f;
    const TransferTable table(tf, step, volume.value_min, volume.value_max);
    MacroCells cells(volume, 4);
    if (!fix)   // the cell's own voxels only: B c .. B (c + 1) - 1
        for (int z = 0; z < cells.dims.z; ++z)
            for (int y = 0; y < cells.dims.y; ++y)
                for (int x = 0; x < cells.dims.x; ++x) {
                    float hi = -INFINITY;
                    for (int k = 4 * z; k < std::min(4 * z + 4, 33); ++k)
                        for (int j = 4 * y; j < std::min(4 * y + 4, 33); ++j)
                            for (int i = 4 * x; i < std::min(4 * x + 4, 33); ++i) hi = std::max(hi, volume.value(i, j, k));
                    cells.value_max[cells.index({x, y, z})] = hi;
                }
    const std::vector<std::uint8_t> visible = visible_cells(cells, table);
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), 30.0, 20.0, 30.0, 48, 48);
    double worst = 0.0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            const VoxelRay ray = voxel_ray(volume, camera.ray_through_pixel(x, y));
            if (!ray.hit) continue;
            glm::vec4 plain(0.0f), skipping(0.0f);
            march(ray, step, [&](glm::vec3 p, float length) {
                plain += (1.0f - plain.a) * table.lookup_for_length(grid.linear_in_box(p), length);
                return true;
            });
            const MarchSamples samples(ray, step);
            march_skipping(cells, samples, [&](std::size_t c) { return !visible[c]; }, [&](int k0, int k1) {
                for (int k = k0; k < k1; ++k)
                    skipping += (1.0f - skipping.a) *
                                table.lookup_for_length(grid.linear_in_box(samples.position(k)), samples.length_mm(k));
                return true;
            });
            for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::fabs(plain[c] - skipping[c])));
        }
    return worst;
}

}  // namespace

std::vector<StabilityCase> compositing_cases() {
    return {
        {"CompositingOrder", "largest |front-to-back - back-to-front|, 200 random rays", 1e-5,
         compositing_order_error},
        {"EarlyTerminationBound", "worst error / (eps c_max) over rays, eps = 1e-3, 1e-4 (0: bit-identical)",
         1.0, early_termination_ratio},
        {"ZeroGradientShading", "fraction of pixels not finite in [0, 1], shaded box:24", 0.0,
         zero_gradient_bad_pixels},
        {"GradientEstimators", "mean normal error, degrees, distance field on the sphere r = 12 mm", 0.5,
         gradient_estimator_angle},
        {"SheppLoganFloatFlip", "grid nodes of a 48^3 Shepp-Logan below zero", 0.0, shepp_logan_negative_nodes},
        {"EmptySpaceSkippingBorder", "largest |skipping - every sample|, sparse bright voxels, 4^3 cells", 0.0,
         skipping_without_border_error},
    };
}
