// Jittered sample positions (docs/05_making_it_right.md, "Wood grain and jitter").
//
// Every ray of chapter 04 samples at the same fractions of its steps, t_k = (k + 1/2) step from
// its entry point.  Where the entry points of neighbouring rays line up (a flat face of the box)
// the samples form flat sheets in the volume, and the sampling error, the same on every sheet,
// draws their intersections with the data as rings: "wood grain".
//
// Jitter moves each ray's samples to t_k = (k + o) step with an offset o in [0, 1) from a hash of
// the pixel: the error becomes noise, uncorrelated from pixel to pixel, and (averaged over o)
// the sum  sum_k f(t_k) step  is an unbiased estimate of the integral (a randomly shifted grid).
// The offset is a pure function of (x, y, seed), never of time or a global generator, so an
// image is the same on every run and for any thread count, and golden tests keep working.
#pragma once

#include <cstdint>

#include "ray_march.h"

// PCG hash (Jarzynski and Olano, "Hash functions for GPU rendering", JCGT 2020): one 32-bit
// PCG step followed by its output permutation.  The same code runs in GLSL.
constexpr std::uint32_t pcg_hash(std::uint32_t v) {
    const std::uint32_t state = v * 747796405u + 2891336453u;
    const std::uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// [quote:pixel_jitter] the jitter offset of a pixel: a hash of (x, y), never of time
// The jitter offset of pixel (x, y), in [0, 1): the top 24 bits of a nested hash, scaled by
// 2^-24 so the float is exact and never reaches 1.
inline float pixel_jitter(int x, int y, std::uint32_t seed = 0u) {
    // [exercise:jitter_offset] hash x, y and the seed with pcg_hash; the top 24 bits, scaled into [0, 1)
    const std::uint32_t h = pcg_hash(std::uint32_t(x) + pcg_hash(std::uint32_t(y) + pcg_hash(seed)));
    return float(h >> 8u) * (1.0f / 16777216.0f);
    // [/exercise:jitter_offset] stub: return 0.5f;
}
// [/quote:pixel_jitter]

// march() with the sample of each step at fraction `offset` of it instead of its midpoint:
// full steps at entry + (k + offset) step_voxel, the residual step's sample at
// n step + offset residual.  offset = 0.5 gives exactly march()'s positions (the same float
// operations: k + 1/2 is exact), so --jitter off reproduces chapter 04 bit for bit.
template <class Visit>
inline void march_with_offset(const VoxelRay& ray, float step_mm, float offset, Visit&& visit) {
    const RaySteps steps = ray_steps(ray.length_mm, step_mm);
    const glm::vec3 step_voxel = step_mm * ray.direction_voxel;   // one full step, voxels
    for (int k = 0; k < steps.full_steps; ++k) {
        if (!visit(ray.entry_voxel + (float(k) + offset) * step_voxel, step_mm)) return;
    }
    if (steps.residual_mm > 0.0f) {
        const float t = float(steps.full_steps) * step_mm + offset * steps.residual_mm;
        visit(ray.entry_voxel + t * ray.direction_voxel, steps.residual_mm);
    }
}
