// The ray-box slab test (docs/01_rays_and_boxes.md, eq. 1-2).
//
// A ray r(t) = origin + t * direction meets the axis-aligned box [box_min, box_max] where it is
// inside all three slabs  box_min[i] <= r_i(t) <= box_max[i].  Per axis the slab is entered and
// left at t = (box_min[i] - origin[i]) / direction[i] and (box_max[i] - origin[i]) / direction[i];
// the ray is in the box from the latest entry to the earliest exit.
//
// Boundary policy (tested case by case in tests/test_ray_box.cpp):
//  * The box is closed: a ray that touches an edge or a corner (t_near == t_far) hits it, and a
//    degenerate box (box_min[i] == box_max[i]) can be hit.
//  * A direction component of +0 or -0 makes that axis no constraint when origin[i] lies in
//    [box_min[i], box_max[i]] (the plane itself included) and a miss otherwise.  The axis is
//    decided by comparison, never by 0 * inf, so no NaN can arise.
//  * Only the part with t >= 0 counts: t_near is clamped to 0 (origin inside the box), and a box
//    wholly behind the origin is a miss.
//  * t_far is widened by 1 + 2 gamma(3) (pbrt-v3), so rounding cannot open holes at edges and
//    corners of boxes far from the origin.
#pragma once

#include <cmath>
#include <utility>

#include <glm/glm.hpp>

struct RayBoxHit {
    bool hit = false;
    float t_near = 0.0f;   // where the ray enters the box, >= 0
    float t_far = 0.0f;    // where it leaves, >= t_near
};

// gamma(n) = n u / (1 - n u), u = 2^-24: the rounding bound of n float operations (pbrt-v3).
constexpr float rounding_gamma(int n) {
    constexpr float u = 0.5f * 1.1920928955078125e-7f;
    return (float(n) * u) / (1.0f - float(n) * u);
}

inline RayBoxHit intersect_ray_box(glm::vec3 origin, glm::vec3 direction, glm::vec3 box_min,
                                   glm::vec3 box_max) {
    float t_near = 0.0f;                           // only t >= 0 counts
    float t_far = INFINITY;
    for (int axis = 0; axis < 3; ++axis) {
        if (direction[axis] == 0.0f) {             // true for +0 and -0: the ray is parallel
            if (origin[axis] < box_min[axis] || origin[axis] > box_max[axis]) return {};
            continue;                              // inside this slab for every t
        }
        // [exercise:slab_update] update the interval for this axis's slab (docs/01, eq. 1-2)
        const float inv_direction = 1.0f / direction[axis];
        float t_enter = (box_min[axis] - origin[axis]) * inv_direction;
        float t_leave = (box_max[axis] - origin[axis]) * inv_direction;
        if (t_enter > t_leave) std::swap(t_enter, t_leave);
        t_leave *= 1.0f + 2.0f * rounding_gamma(3);  // conservative against rounding (pbrt-v3)
        t_near = t_enter > t_near ? t_enter : t_near;
        t_far = t_leave < t_far ? t_leave : t_far;
        if (t_near > t_far) return {};             // closed box: t_near == t_far still hits
        // [/exercise:slab_update]
    }
    return {true, t_near, t_far};
}
