// Pre-integrated classification (docs/05_making_it_right.md, "Pre-integration"; Engel, Kraus and
// Ertl 2001; ../shared/reference/accuracy.md section 4).
//
// Post-classification looks the transfer function up at one value per step.  A transfer-function
// feature narrower than the change of the value over one step falls between two samples and is
// missed: the error is O(1), not O(step).  Pre-integration takes the value as linear between the
// two ends of each step, s(w) = (1 - w) s_front + w s_back for w in [0, 1], and integrates the
// emission-absorption model over the whole segment, for every pair (s_front, s_back) once, into
// a 2D table for the fixed step length d:
//     alpha = 1 - exp(-d int_0^1 tau(s(w)) dw)                                      (docs/05, eq. 5)
//     C     = d int_0^1 c(s(w)) tau(s(w)) exp(-d int_0^w tau(s(w')) dw') dw        (docs/05, eq. 6)
// with tau = -ln(max(1 - alpha_unit, 1e-6)) / unit_distance the extinction per mm (the opacity
// per unit length of transfer_function.h, as KVS's PreIntegrationTable2D clamps it).
//
// How the table is computed: NOT by the integral-function shortcut (C ~ d (K(s_b) - K(s_f)) /
// (s_b - s_f), which ignores the attenuation inside the segment and so overestimates C for dense
// segments), but by integrating each entry numerically: the segment is cut into one sub-step per
// table bin it crosses (at least one), each sub-step takes tau and c at its midpoint and is
// composited front to back exactly for constant coefficients (Max's solution).  The diagonal
// s_front = s_back is then one sub-step: alpha = 1 - exp(-tau d), exactly the corrected opacity of
// post-classification.  256 entries cost about N^3 / 3 = 5.6 million sub-steps, tens of ms, once.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "ray_march.h"
#include "transfer_function.h"

struct PreIntegrationTable {
    float value_lo = 0.0f, value_hi = 1.0f;   // the values the table spans
    float step_mm = 1.0f;                     // the segment length d it was integrated for
    int entries = 0;                          // N values per axis
    std::vector<glm::vec4> rgba;              // N * N: [front + N back], premultiplied colour, alpha

    PreIntegrationTable() = default;
    PreIntegrationTable(const TransferFunction& tf, float step, float lo, float hi, int n = 256)
        : value_lo(lo), value_hi(hi > lo ? hi : lo + 1.0f), step_mm(step), entries(std::max(n, 2)) {
        const int N = entries;
        // tau (per mm) and colour at each table value: the transfer function, tabulated.
        std::vector<float> tau(static_cast<std::size_t>(N));
        std::vector<glm::vec3> colour(static_cast<std::size_t>(N));
        for (int i = 0; i < N; ++i) {
            const float value = value_of(float(i));
            const float alpha_unit = tf.opacity_at(value);
            tau[std::size_t(i)] = -std::log(std::max(1.0f - alpha_unit, 1e-6f)) / tf.unit_distance_mm;
            colour[std::size_t(i)] = tf.colour_at(value);
        }
        auto linear = [](const auto& table, float u) {   // linear between table values
            const int i = std::min(int(u), int(table.size()) - 2);
            const float f = u - float(i);
            return table[std::size_t(i)] + f * (table[std::size_t(i) + 1] - table[std::size_t(i)]);
        };
        // [quote:preintegration_entry] one table entry: the segment cut into a sub-step per bin, composited exactly
        rgba.assign(std::size_t(N) * std::size_t(N), glm::vec4(0.0f));
        for (int back = 0; back < N; ++back)
            for (int front = 0; front < N; ++front) {
                // [exercise:segment_integral] the entry (front, back): eq. 5 and 6, the segment cut into sub-steps
                // Sub-steps: one per bin crossed (eq. 5 and 6 by the midpoint rule in w).
                const int sub_steps = std::max(1, std::abs(back - front));
                const double sub_mm = double(step_mm) / sub_steps;
                double transmittance = 1.0;
                glm::dvec3 c(0.0);
                for (int j = 0; j < sub_steps; ++j) {
                    const float w = (float(j) + 0.5f) / float(sub_steps);
                    const float u = float(front) + w * float(back - front);
                    const float tau_mid = linear(tau, u);
                    if (tau_mid <= 0.0f) continue;
                    const double alpha_sub = 1.0 - std::exp(-double(tau_mid) * sub_mm);
                    c += transmittance * alpha_sub * glm::dvec3(linear(colour, u));
                    transmittance *= 1.0 - alpha_sub;
                }
                rgba[std::size_t(front) + std::size_t(N) * std::size_t(back)] =
                    glm::vec4(glm::vec3(c), float(1.0 - transmittance));
                // [/exercise:segment_integral]
            }
        // [/quote:preintegration_entry]
        index_scale_ = float(N - 1) / (value_hi - value_lo);
    }

    // The table value of index u, and back.
    float value_of(float u) const { return value_lo + (value_hi - value_lo) * u / float(entries - 1); }

    // The segment of length step_mm from s_front to s_back: bilinear between the four entries
    // around (s_front, s_back), as a GPU's 2D texture reads it.
    glm::vec4 lookup(float s_front, float s_back) const {
        const float last = float(entries - 1);
        const float uf = std::clamp((s_front - value_lo) * index_scale_, 0.0f, last);
        const float ub = std::clamp((s_back - value_lo) * index_scale_, 0.0f, last);
        const int f0 = std::min(int(uf), entries - 2), b0 = std::min(int(ub), entries - 2);
        const float wf = uf - float(f0), wb = ub - float(b0);
        const glm::vec4* row0 = &rgba[std::size_t(f0) + std::size_t(entries) * std::size_t(b0)];
        const glm::vec4* row1 = row0 + entries;
        const glm::vec4 near_back = row0[0] + wf * (row0[1] - row0[0]);
        const glm::vec4 far_back = row1[0] + wf * (row1[1] - row1[0]);
        return near_back + wb * (far_back - near_back);
    }

    // A segment of another length (the partial first and last segments of a ray): the same
    // values over length_mm have optical depth scaled by length / d, so alpha' = 1 - (1 - alpha)
    // ^(length / d) exactly; the colour is scaled with alpha (exact for constant colour).
    glm::vec4 lookup(float s_front, float s_back, float length_mm) const {
        const glm::vec4 full = lookup(s_front, s_back);
        if (length_mm == step_mm || !(full.a > 0.0f)) return full;
        const float alpha = 1.0f - std::pow(1.0f - full.a, length_mm / step_mm);
        return glm::vec4(glm::vec3(full) * (alpha / full.a), alpha);
    }

private:
    float index_scale_ = 1.0f;   // (N - 1) / (value_hi - value_lo)
};

// The segments of a ray for pre-integration: boundaries at the entry (t = 0), at the sample
// positions of march_with_offset's full steps, entry + (k + offset) step_voxel (0.5 without
// jitter: chapter 04's midpoints), and at the exit (t = L).  Calls visit(p_back_voxel, length_mm)
// for each segment in order, with p_back its far end; the caller keeps the value at the near end
// from the previous call (the entry's for the first).  Segments between two samples report
// exactly step_mm; the first and the last report their true lengths.  visit returns false to stop.
template <class Visit>
inline void march_segments(const VoxelRay& ray, float step_mm, float offset, Visit&& visit) {
    const glm::vec3 step_voxel = step_mm * ray.direction_voxel;   // one full step, voxels
    float t_previous = 0.0f;
    for (int k = 0;; ++k) {
        const float t = (float(k) + offset) * step_mm;   // computed, not accumulated
        if (t >= ray.length_mm) break;
        if (t > t_previous) {
            const float length = k == 0 ? t : step_mm;
            if (!visit(ray.entry_voxel + (float(k) + offset) * step_voxel, length)) return;
            t_previous = t;
        }
    }
    if (ray.length_mm > t_previous)
        visit(ray.entry_voxel + ray.length_mm * ray.direction_voxel, ray.length_mm - t_previous);
}
