// Stability cases about geometry: the slab test's edge cases, marching far from the origin, an
// odd-width volume, an anisotropic volume seen at an angle, the residual last step, the eye inside
// the box, the step in texture units.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "camera.h"
#include "ground_truth.h"
#include "phantoms.h"
#include "ray_box.h"
#include "ray_march.h"
#include "sampler.h"
#include "stability_cases.h"
#include "transfer_function.h"

namespace {

// ---- slab test ----------------------------------------------------------------------------------
// The textbook slab test (Smits' branch on the sign of d, no zero handling, no rounding margin),
// as in tests/test_ray_box.cpp, which checks each of accuracy.md section 5's cases one by one;
// here they are counted together, plus rays aimed just inside the edges of a box far away.
RayBoxHit naive_slab(glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi) {
    float t_near = -INFINITY, t_far = INFINITY;
    for (int i = 0; i < 3; ++i) {
        const float inv = 1.0f / d[i];
        float t0, t1;
        if (d[i] >= 0.0f) { t0 = (lo[i] - o[i]) * inv; t1 = (hi[i] - o[i]) * inv; }
        else { t0 = (hi[i] - o[i]) * inv; t1 = (lo[i] - o[i]) * inv; }
        t_near = t0 > t_near ? t0 : t_near;
        t_far = t1 < t_far ? t1 : t_far;
    }
    if (!(t_near <= t_far) || t_far < 0.0f) return {};
    return {true, std::max(t_near, 0.0f), t_far};
}

// The same test in double on the same float inputs: the reference for "does this ray hit".
bool exact_hit(glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi) {
    double t_near = 0.0, t_far = INFINITY;
    for (int i = 0; i < 3; ++i) {
        if (d[i] == 0.0f) {
            if (o[i] < lo[i] || o[i] > hi[i]) return false;
            continue;
        }
        double t0 = (double(lo[i]) - o[i]) / d[i], t1 = (double(hi[i]) - o[i]) / d[i];
        if (t0 > t1) std::swap(t0, t1);
        t_near = std::max(t_near, t0);
        t_far = std::min(t_far, t1);
    }
    return t_near <= t_far;
}

// Wrong answers over the zero-component cases (-0 inside a slab, origin on a slab plane with a
// zero component, both signs, first and later axis) and 20000 rays aimed just inside the edges
// of a unit box 3 km away (Ize 2013: holes).
double slab_wrong_answers(bool fix) {
    auto test = [&](glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi) {
        return fix ? intersect_ray_box(o, d, lo, hi) : naive_slab(o, d, lo, hi);
    };
    int wrong = 0;
    const glm::vec3 lo(0.0f), hi(1.0f);
    for (int axis : {0, 2})
        for (float zero : {+0.0f, -0.0f})
            for (float plane : {0.25f, 0.0f, 1.0f}) {   // inside the slab, on its two planes
                glm::vec3 o(0.5f), d(0.0f);
                const int along = axis == 0 ? 1 : 0;
                o[axis] = plane;
                d[axis] = zero;
                o[along] = -1.0f;
                d[along] = 1.0f;
                const RayBoxHit hit = test(o, d, lo, hi);   // policy: closed box, a hit at t = 1
                wrong += !hit.hit || std::isnan(hit.t_near) || hit.t_near != 1.0f;
            }
    std::mt19937 rng(7u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const glm::vec3 far_lo(3000.0f, 2000.0f, 1000.0f), far_hi = far_lo + 1.0f;
    for (int n = 0; n < 20000; ++n) {
        // A point on a random edge, pulled 1e-6 of the box inside on both faces.
        glm::vec3 p;
        const int free_axis = n % 3;
        for (int a = 0; a < 3; ++a)
            p[a] = a == free_axis ? far_lo[a] + u(rng) : (u(rng) < 0.5f ? far_lo[a] + 1e-6f : far_hi[a] - 1e-6f);
        const glm::vec3 o(0.0f, 0.0f, 0.0f), d = glm::normalize(p - o);
        if (!exact_hit(o, d, far_lo, far_hi)) continue;    // rounding of d took it outside: no verdict
        wrong += !test(o, d, far_lo, far_hi).hit;
    }
    return wrong;
}

// ---- large coordinates --------------------------------------------------------------------------
// A 100 mm volume whose world position is 1e6 mm from the origin (a scanner frame).  The naive
// renderer marches in world coordinates in float: positions near 1e6 are quantised to 1/16 mm.
// The project moves the ray into the volume's own frame in double (the volume is the world,
// volume.h) and marches from the entry point in voxel coordinates (ray_march.h).
// Error: the largest distance, in voxels, of a sample from where it should be.
double large_coordinates_error(bool fix) {
    const Volume volume = make_volume("far", {101, 101, 101}, {1.0, 1.0, 1.0}, VoxelType::uint8);
    const glm::dvec3 offset(1.0e6, -0.7e6, 0.4e6);        // where the scanner puts the volume
    const glm::dvec3 eye_in_volume(50.3, -180.0, 61.7);   // mm, in the volume's frame
    const float step = 0.5f;
    double worst = 0.0;
    for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i) {
            const glm::dvec3 d = glm::normalize(glm::dvec3(-0.2 + 0.04 * i, 1.0, -0.25 + 0.04 * j));
            // Reference: the entry in double, samples at t_near + (k + 1/2) step.
            double t_near = 0.0, t_far = INFINITY;
            for (int a = 0; a < 3; ++a) {
                double t0 = (0.0 - eye_in_volume[a]) / d[a], t1 = (100.0 - eye_in_volume[a]) / d[a];
                if (t0 > t1) std::swap(t0, t1);
                t_near = std::max(t_near, t0);
                t_far = std::min(t_far, t1);
            }
            if (!(t_near < t_far)) continue;
            std::vector<glm::vec3> samples;
            if (fix) {
                const Ray world{offset + eye_in_volume, d};
                const Ray in_volume{world.origin - offset, world.direction};   // in double
                march(voxel_ray(volume, in_volume), step, [&](glm::vec3 p, float) {
                    samples.push_back(p);
                    return true;
                });
            } else {
                const glm::vec3 o = glm::vec3(offset + eye_in_volume), df = glm::vec3(d);
                const glm::vec3 lo = glm::vec3(offset), hi = glm::vec3(offset + 100.0);
                const RayBoxHit hit = intersect_ray_box(o, df, lo, hi);
                if (!hit.hit) { worst = std::max(worst, 1e3); continue; }
                const int n = int((hit.t_far - hit.t_near) / step);
                for (int k = 0; k < n; ++k)
                    samples.push_back((o + (hit.t_near + (float(k) + 0.5f) * step) * df) - lo);
            }
            for (std::size_t k = 0; k + 1 < samples.size(); ++k) {   // the last may be the residual
                const glm::dvec3 exact = eye_in_volume + (t_near + (double(k) + 0.5) * step) * d;
                worst = std::max(worst, glm::length(glm::dvec3(samples[k]) - exact));
            }
        }
    return worst;
}

// ---- silhouettes of a sphere: odd width, anisotropic spacing ------------------------------------
// MIP of a sphere volume (1 inside) against the exact sphere: the fraction of pixels whose
// inside/outside verdict is wrong, ignoring pixels within `band_mm` of the true silhouette.
// The camera frames `volume`; the rays march through `geometry` (the same, or the naive one).
template <class Sample>
double silhouette_error(const Volume& volume, const Volume& geometry, double radius_mm,
                        glm::dvec3 centre_mm, double azimuth, double elevation, double band_mm,
                        Sample&& sample) {
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), azimuth,
                                       elevation, 30.0, 64, 64);
    int wrong = 0, counted = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const Ray ray = camera.ray_through_pixel(x, y);
            const glm::dvec3 to_centre = centre_mm - ray.origin;
            const double along = glm::dot(to_centre, ray.direction);
            const double miss_mm = glm::length(to_centre - along * ray.direction);   // closest approach
            if (std::fabs(miss_mm - radius_mm) < band_mm) continue;
            const bool inside = miss_mm < radius_mm;
            float max_value = 0.0f;
            const VoxelRay voxel = voxel_ray(geometry, ray);
            if (voxel.hit)
                march(voxel, 1.0f, [&](glm::vec3 p, float) {
                    max_value = std::max(max_value, sample(p));
                    return true;
                });
            wrong += inside != (max_value >= 0.5f);
            ++counted;
        }
    return counted ? double(wrong) / counted : 1.0;
}

// An odd-width uint8 sphere (41 voxels a row).  The naive reader takes rows as padded to 4
// bytes, as glTexImage3D does with the default GL_UNPACK_ALIGNMENT of 4 (pitfalls.md, 5): row j
// of slice k starts at 44 (j + 41 k) instead of 41 (j + 41 k), and the sphere is sheared.
double odd_width_error(bool fix) {
    Volume volume = make_volume("odd", {41, 41, 41}, {5.0, 5.0, 5.0}, VoxelType::uint8);
    const glm::dvec3 centre = 0.5 * volume.bounds_max_mm();
    const double radius = 70.0;
    for (int k = 0; k < 41; ++k)
        for (int j = 0; j < 41; ++j)
            for (int i = 0; i < 41; ++i)
                volume.bytes[volume.index(i, j, k)] =
                    glm::length(glm::dvec3(i, j, k) * 5.0 - centre) <= radius ? 1 : 0;
    volume.update_value_range();
    Volume padded = make_volume("odd-as-padded", {44, 41, 41}, {5.0, 5.0, 5.0}, VoxelType::uint8);
    std::copy(volume.bytes.begin(), volume.bytes.end(), padded.bytes.begin());   // same bytes
    const VoxelGrid<std::uint8_t> right(volume, volume.voxels<std::uint8_t>());
    const VoxelGrid<std::uint8_t> wrong(padded, padded.voxels<std::uint8_t>());
    return silhouette_error(volume, volume, radius, centre, 25.0, 15.0, 7.5,
                            [&](glm::vec3 p) { return fix ? right.linear(p) : wrong.linear(p); });
}

// aniso-sphere: z spacing about twice x and y.  The naive renderer takes every voxel as a cube of
// the x spacing (dimensions and spacing not kept apart, pitfalls.md 6): the sphere is squashed.
double anisotropic_error(bool fix) {
    const Volume volume = make_builtin_volume("aniso-sphere:48");
    Volume cubes = volume;
    cubes.spacing_mm = glm::dvec3(volume.spacing_mm.x);
    const Volume& geometry = fix ? volume : cubes;
    const VoxelGrid<float> grid(geometry, geometry.voxels<float>());
    double worst = 0.0;
    for (glm::dvec2 view : {glm::dvec2(30.0, 40.0), glm::dvec2(-60.0, 10.0), glm::dvec2(0.0, 80.0)})
        worst = std::max(worst, silhouette_error(volume, geometry, kSphereRadius * kPhantomMmPerUnit,
                                                 glm::dvec3(kPhantomMmPerUnit), view.x, view.y, 10.0,
                                                 [&](glm::vec3 p) { return grid.linear(p); }));
    return worst;
}

// ---- the residual step --------------------------------------------------------------------------
// The integral of the constant 1 along a ray through the box is its length.  The naive march takes
// floor(L / step) whole steps and drops the rest (pitfalls.md 10); march() ends with the residual.
// Error: the largest |integral - L| over 500 random rays, mm.
double residual_step_error(bool fix) {
    const Volume volume = make_volume("box", {11, 7, 5}, {1.0, 1.3, 2.1}, VoxelType::uint8);
    const float step = 0.7f;
    std::mt19937 rng(11u);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const glm::dvec3 centre = 0.5 * volume.bounds_max_mm();
    double worst = 0.0;
    for (int n = 0; n < 500; ++n) {
        const glm::dvec3 eye = centre + 30.0 * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
        const Ray ray{eye, glm::normalize(centre + 4.0 * glm::dvec3(u(rng), u(rng), u(rng)) - eye)};
        const VoxelRay voxel = voxel_ray(volume, ray);
        if (!voxel.hit) continue;
        double integral = 0.0;
        if (fix) {
            march(voxel, step, [&](glm::vec3, float length) { integral += length; return true; });
        } else {
            const int whole = int(voxel.length_mm / step);
            for (int k = 0; k < whole; ++k) integral += step;
        }
        worst = std::max(worst, std::fabs(integral - voxel.length_mm));
    }
    return worst;
}

// ---- the eye inside the box ------------------------------------------------------------------------
// pitfalls.md 10: with the eye inside the volume only what lies in front of it counts.  The slab
// test gives an entry behind the eye (t_near < 0); the project clamps t_near to 0
// (intersect_ray_box, common/ray_box.h), the naive start is that entry.  The integral of the
// constant 1 along the ray is then the distance from the eye to the exit.
// Error: the largest |integral - that distance| over 500 random eyes inside and directions, mm.
double eye_inside_error(bool fix) {
    const Volume volume = make_volume("box", {11, 7, 5}, {1.0, 1.3, 2.1}, VoxelType::uint8);
    const glm::dvec3 hi = volume.bounds_max_mm();
    const float step = 0.7f;
    std::mt19937 rng(12u);
    std::uniform_real_distribution<double> u(0.0, 1.0), v(-1.0, 1.0);
    double worst = 0.0;
    for (int n = 0; n < 500; ++n) {
        const glm::dvec3 eye = glm::dvec3(0.05 + 0.9 * u(rng), 0.05 + 0.9 * u(rng), 0.05 + 0.9 * u(rng)) * hi;
        const glm::dvec3 d = glm::normalize(glm::dvec3(v(rng), v(rng), v(rng)));
        double t_enter = -INFINITY, t_exit = INFINITY;   // the slab test in double, no clamp
        for (int a = 0; a < 3; ++a) {
            double t0 = (0.0 - eye[a]) / d[a], t1 = (hi[a] - eye[a]) / d[a];
            if (t0 > t1) std::swap(t0, t1);
            t_enter = std::max(t_enter, t0);
            t_exit = std::min(t_exit, t1);
        }
        double integral = 0.0;
        if (fix) {
            march(voxel_ray(volume, {eye, d}), step, [&](glm::vec3, float length) { integral += length; return true; });
        } else {
            integral = t_exit - t_enter;   // every step from the entry behind the eye to the exit
        }
        worst = std::max(worst, std::fabs(integral - t_exit));
    }
    return worst;
}

// ---- the step in texture units -------------------------------------------------------------------
// pitfalls.md, "Step length in texture units": marching through the texture's [0, 1]^3 with one
// step length samples each axis at its own rate in mm when the volume is not a cube.  A
// homogeneous medium of 0.05 opacity per mm in 64 x 64 x 16 voxels of 1 mm, crossed along x, y, z
// and a diagonal, each step's opacity corrected for step_mm = 0.5 mm (docs/03, eq. 3).  The
// project steps in mm (voxel_ray's direction is voxels per mm); naive: 0.5 mm along x in texture
// units (1/126 of the box), the same fraction of the box in every direction.
// Error: the largest |alpha - (1 - 0.95^L)| over the four rays, L the chord in mm.
double texture_unit_step_error(bool fix) {
    const Volume volume = make_volume("flat", {64, 64, 16}, {1.0, 1.0, 1.0}, VoxelType::uint8);
    const float step_mm = 0.5f;
    const float alpha_per_step = 1.0f - std::pow(0.95f, step_mm);
    const glm::dvec3 centre = 0.5 * volume.bounds_max_mm();
    double worst = 0.0;
    for (glm::dvec3 d : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1), glm::normalize(glm::dvec3(1, 1, 1))}) {
        const VoxelRay ray = voxel_ray(volume, {centre - 200.0 * d, d});
        float alpha = 0.0f;
        auto composite = [&](float length, float step) {   // one step of `length`, opacity made for `step`
            alpha += (1.0f - alpha) * (length == step ? alpha_per_step : corrected_opacity(alpha_per_step, length, step));
        };
        if (fix) {
            march(ray, step_mm, [&](glm::vec3, float length) { composite(length, step_mm); return true; });
        } else {
            const glm::vec3 to_texture = 1.0f / glm::vec3(volume.dims - 1);        // voxel -> [0, 1]
            const float chord_texture = glm::length(ray.length_mm * ray.direction_voxel * to_texture);
            const float step_texture = step_mm * to_texture.x;                    // 0.5 mm along x
            const int whole = int(chord_texture / step_texture);
            for (int k = 0; k < whole; ++k) composite(step_texture, step_texture);
            composite(chord_texture - whole * step_texture, step_texture);
        }
        worst = std::max(worst, std::fabs(alpha - (1.0 - std::pow(0.95, double(ray.length_mm)))));
    }
    return worst;
}

}  // namespace

std::vector<StabilityCase> geometry_cases() {
    return {
        {"SlabEdgeCases", "wrong slab verdicts: zero components, on-plane origins, rays just inside far edges",
         0.0, slab_wrong_answers},
        {"LargeCoordinates", "largest sample position error, voxels, volume 1e6 mm from the origin", 1e-3,
         large_coordinates_error},
        {"OddWidthVolume", "fraction of wrong silhouette pixels, 41-voxel rows", 0.0, odd_width_error},
        {"AnisotropicSphereStaysRound", "fraction of wrong silhouette pixels, aniso-sphere:48 at 3 views",
         0.0, anisotropic_error},
        {"ResidualLastStep", "largest |integral of 1 - ray length|, mm", 1e-4, residual_step_error},
        {"EyeInsideTheBox", "largest |integral of 1 - distance from the eye to the exit|, mm", 1e-4,
         eye_inside_error},
        {"StepInTextureUnits", "largest alpha error, homogeneous 64 x 64 x 16 voxels of 1 mm, along x, y, z, diagonal",
         1e-4, texture_unit_step_error},
    };
}
