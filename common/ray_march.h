// Marching a ray through the volume (docs/02_sampling.md, "Marching").
//
// 1. The world ray is intersected with the box (common/ray_box.h) and moved into voxel
//    coordinates, starting at its entry point: marching happens in a small, normalised box
//    [0, dims - 1], never in large world coordinates (../shared/reference/pitfalls.md, 11).
// 2. The segment [t_near, t_far], of length L mm, is cut into n = floor(L / step) full steps and
//    one residual step of length L - n step, so the ray ends exactly at t_far: no missed end,
//    and a ray that only grazes the box (L = 0) takes no sample at all.
// 3. Each step is represented by the sample at its midpoint (the midpoint rule: error O(step^2)
//    for a smooth integrand) and carries its length, so integrals and opacities use the true
//    length of the residual step.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

#include "camera.h"
#include "ray_box.h"
#include "volume.h"

struct VoxelRay {
    bool hit = false;
    glm::vec3 entry_voxel{0.0f};      // where the ray enters the box, voxel coordinates
    glm::vec3 direction_voxel{0.0f};  // voxels moved per mm along the ray (d / spacing)
    float length_mm = 0.0f;           // t_far - t_near
    float t_near_mm = 0.0f;           // distance from the camera to the entry point
};

inline VoxelRay voxel_ray(const Volume& volume, const Ray& ray) {
    // Intersect in voxel coordinates: the box is [0, dims - 1] there, and t stays in mm
    // because both the origin and the direction are divided by the same spacing.
    const glm::dvec3 origin_voxel = ray.origin / volume.spacing_mm;
    const glm::dvec3 direction_voxel = ray.direction / volume.spacing_mm;
    const RayBoxHit hit = intersect_ray_box(glm::vec3(origin_voxel), glm::vec3(direction_voxel),
                                            glm::vec3(0.0f), glm::vec3(volume.dims - 1));
    VoxelRay out;
    if (!hit.hit) return out;
    out.hit = true;
    out.entry_voxel = glm::vec3(origin_voxel + double(hit.t_near) * direction_voxel);   // in double
    out.direction_voxel = glm::vec3(direction_voxel);
    out.length_mm = hit.t_far - hit.t_near;
    out.t_near_mm = hit.t_near;
    return out;
}

// The steps of a ray of length `length_mm`: n full steps of `step_mm`, then the residual.
struct RaySteps {
    int full_steps = 0;          // floor(length / step)
    float residual_mm = 0.0f;    // length - full_steps * step, in [0, step)
};

inline RaySteps ray_steps(float length_mm, float step_mm) {
    RaySteps steps;
    steps.full_steps = int(std::floor(length_mm / step_mm));
    steps.residual_mm = length_mm - float(steps.full_steps) * step_mm;
    if (steps.residual_mm < 0.0f) { steps.residual_mm = 0.0f; }   // rounding of the floor
    if (steps.residual_mm >= step_mm) { ++steps.full_steps; steps.residual_mm -= step_mm; }
    return steps;
}

// Visits each step's midpoint in voxel coordinates with the step's length:
// visit(glm::vec3 p_voxel, float step_length_mm) returns false to stop early.
// Step k's midpoint is computed, not accumulated (no drift), as entry + (k + 1/2) * step_voxel;
// k + 1/2 is exact in float, so walking the steps in any order gives the same positions.
// [quote:march] the steps of one ray: n full steps at their midpoints, then the residual step
template <class Visit>
inline void march(const VoxelRay& ray, float step_mm, Visit&& visit) {
    const RaySteps steps = ray_steps(ray.length_mm, step_mm);
    const glm::vec3 step_voxel = step_mm * ray.direction_voxel;   // one full step, voxels
    float k_half = 0.5f;                                           // k + 1/2
    for (int k = 0; k < steps.full_steps; ++k, k_half += 1.0f) {
        if (!visit(ray.entry_voxel + k_half * step_voxel, step_mm)) return;
    }
    // [exercise:residual_step] the last, shorter step: its midpoint and its own length (docs/02, eq. 1)
    if (steps.residual_mm > 0.0f) {
        const float t = float(steps.full_steps) * step_mm + 0.5f * steps.residual_mm;
        visit(ray.entry_voxel + t * ray.direction_voxel, steps.residual_mm);
    }
    // [/exercise:residual_step]
}
// [/quote:march]
