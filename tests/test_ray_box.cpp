// The slab test's failure cases (../shared/reference/accuracy.md section 5), against the
// boundary policy documented in common/ray_box.h.  Each case also runs the textbook version
// below; the cases marked "naive fails" prove the test can tell the two apart.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "ray_box.h"

namespace {

// The textbook slab test (Smits' branching on the sign of d, as usually written): no special
// case for zero components, no rounding margin.
RayBoxHit naive_slab(glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi) {
    float t_near = -INFINITY, t_far = INFINITY;
    for (int i = 0; i < 3; ++i) {
        const float inv = 1.0f / d[i];
        float t0, t1;
        if (d[i] >= 0.0f) { t0 = (lo[i] - o[i]) * inv; t1 = (hi[i] - o[i]) * inv; }
        else { t0 = (hi[i] - o[i]) * inv; t1 = (lo[i] - o[i]) * inv; }
        t_near = t0 > t_near ? t0 : t_near;   // NaN never wins a comparison
        t_far = t1 < t_far ? t1 : t_far;
    }
    if (!(t_near <= t_far) || t_far < 0.0f) return {};
    return {true, std::max(t_near, 0.0f), t_far};
}

const glm::vec3 lo(0.0f), hi(1.0f);

}  // namespace

// 1. d_i = +0 with the origin inside the slab: must not reject.
TEST(RayBox, PlusZeroInsideSlabHits) {
    const auto hit = intersect_ray_box({0.5f, -1.0f, 0.5f}, {+0.0f, 1.0f, 0.0f}, lo, hi);
    ASSERT_TRUE(hit.hit);
    EXPECT_FLOAT_EQ(hit.t_near, 1.0f);
    EXPECT_NEAR(hit.t_far, 2.0f, 1e-6f);
}

// 2. d_i = -0 with the origin inside the slab: branching on d >= 0 takes -0 as positive,
//    1/-0 = -inf, and the slab becomes [+inf, -inf]: a false miss.  (naive fails)
TEST(RayBox, MinusZeroInsideSlabHits) {
    const glm::vec3 o{0.5f, -1.0f, 0.5f}, d{-0.0f, 1.0f, 0.0f};
    EXPECT_TRUE(intersect_ray_box(o, d, lo, hi).hit);
    EXPECT_FALSE(naive_slab(o, d, lo, hi).hit) << "the naive test should show the -0 false miss";
}

// 3. d_i = +-0 with the origin outside the slab: must miss.
TEST(RayBox, ZeroOutsideSlabMisses) {
    for (float zero : {+0.0f, -0.0f}) {
        EXPECT_FALSE(intersect_ray_box({1.5f, -1.0f, 0.5f}, {zero, 1.0f, 0.0f}, lo, hi).hit);
        EXPECT_FALSE(intersect_ray_box({-0.5f, -1.0f, 0.5f}, {zero, 1.0f, 0.0f}, lo, hi).hit);
    }
}

// 4. d_i = +-0 with the origin exactly on a slab plane (0 * inf = NaN in the naive test): the
//    box is closed, so the ray lies on its face and hits.  Both planes, both signs of zero,
//    on the first axis and on a later one.  (naive fails: NaN makes it miss or depend on order)
TEST(RayBox, ZeroOnSlabPlaneHitsClosedBox) {
    int naive_wrong = 0;
    for (int axis : {0, 2}) {
        const int along = axis == 0 ? 1 : 0;   // march along another axis
        for (float plane : {0.0f, 1.0f})
            for (float zero : {+0.0f, -0.0f}) {
                glm::vec3 o(0.5f), d(0.0f);
                o[axis] = plane;
                d[axis] = zero;
                o[along] = -1.0f;
                d[along] = 1.0f;
                const auto hit = intersect_ray_box(o, d, lo, hi);
                ASSERT_TRUE(hit.hit) << "axis " << axis << " plane " << plane << " zero " << zero;
                EXPECT_FALSE(std::isnan(hit.t_near) || std::isnan(hit.t_far));
                EXPECT_FLOAT_EQ(hit.t_near, 1.0f);
                EXPECT_NEAR(hit.t_far, 2.0f, 1e-6f);
                const auto naive = naive_slab(o, d, lo, hi);
                naive_wrong += !naive.hit || std::isnan(naive.t_near) || naive.t_near != 1.0f;
            }
    }
    EXPECT_GT(naive_wrong, 0) << "the naive test should get some on-plane case wrong";
}

// 5. Exact edge and corner hits: t_near == t_far, a closed box counts them.
TEST(RayBox, EdgeAndCornerHitsCount) {
    // Through the edge x = 1, y = 1 (at z = 0.5), diagonally in x-y.
    const auto edge = intersect_ray_box({0.0f, 2.0f, 0.5f}, glm::normalize(glm::vec3(1.0f, -1.0f, 0.0f)), lo, hi);
    ASSERT_TRUE(edge.hit);
    EXPECT_NEAR(edge.t_near, edge.t_far, 1e-6f);
    // From (2, 2, 0) towards (1, 1, 1): the points (2 - s, 2 - s, s) are outside the box for
    // every s except s = 1, the corner itself.
    const glm::vec3 o(2.0f, 2.0f, 0.0f);
    const glm::vec3 d = glm::normalize(glm::vec3(1.0f, 1.0f, 1.0f) - o);
    const auto corner = intersect_ray_box(o, d, lo, hi);
    ASSERT_TRUE(corner.hit);
    EXPECT_NEAR(corner.t_near, std::sqrt(3.0f), 1e-5f);
    EXPECT_NEAR(corner.t_near, corner.t_far, 1e-5f);
    // Moved a little off the corner, the same ray misses.
    EXPECT_FALSE(intersect_ray_box(o + glm::vec3(0.01f, 0.0f, 0.0f), d, lo, hi).hit);
}

// 6. Degenerate boxes (min == max on an axis) can be hit, and missed.
TEST(RayBox, DegenerateBox) {
    const glm::vec3 flat_min(0.0f, 0.5f, 0.0f), flat_max(1.0f, 0.5f, 1.0f);
    const auto hit = intersect_ray_box({0.5f, -1.0f, 0.5f}, {0.0f, 1.0f, 0.0f}, flat_min, flat_max);
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.t_near, 1.5f, 1e-6f);
    EXPECT_NEAR(hit.t_far, 1.5f, 1e-6f);
    EXPECT_FALSE(intersect_ray_box({1.5f, -1.0f, 0.5f}, {0.0f, 1.0f, 0.0f}, flat_min, flat_max).hit);
}

// 7. Origin inside the box: marching starts at t = 0.
TEST(RayBox, OriginInsideStartsAtZero) {
    const auto hit = intersect_ray_box({0.5f, 0.5f, 0.5f}, {1.0f, 0.0f, 0.0f}, lo, hi);
    ASSERT_TRUE(hit.hit);
    EXPECT_EQ(hit.t_near, 0.0f);
    EXPECT_NEAR(hit.t_far, 0.5f, 1e-6f);
}

// 8. A box behind the origin is a miss.
TEST(RayBox, BoxBehindMisses) {
    EXPECT_FALSE(intersect_ray_box({0.5f, 3.0f, 0.5f}, {0.0f, 1.0f, 0.0f}, lo, hi).hit);
}

// 9. Rays that pass just inside an edge: the true interval [t_near, t_far] is positive but
//    tiny, and rounding of (bound - o) / d can make t_near exceed t_far: a hole in the box.
//    Ground truth is the same slab test in double on the same float ray.  Without the
//    1 + 2 gamma(3) margin some of these leak (naive fails); with it none does.  Done for a
//    box at the origin and one far from it.
TEST(RayBox, RaysJustInsideAnEdgeDoNotLeak) {
    auto exact_hit = [](glm::vec3 o, glm::vec3 d, glm::vec3 box_lo, glm::vec3 box_hi) {
        double t_near = -1e300, t_far = 1e300;
        for (int i = 0; i < 3; ++i) {
            double a = (double(box_lo[i]) - o[i]) / d[i], b = (double(box_hi[i]) - o[i]) / d[i];
            if (a > b) std::swap(a, b);
            t_near = std::max(t_near, a);
            t_far = std::min(t_far, b);
        }
        return t_near < t_far && t_far > 0.0;
    };
    int ours_missed = 0, naive_missed = 0, true_hits = 0;
    for (float offset : {1.0f, 100.0f, 1.0e4f}) {
        const glm::vec3 box_lo(offset), box_hi(offset + 1.0f);
        unsigned state = 1u;
        auto uniform = [&] { state = state * 1664525u + 1013904223u; return (state >> 8) / float(1 << 24); };
        for (int k = 0; k < 50000; ++k) {
            // A point a little inside the edge x = max, y = max, and a ray through it that
            // crosses the edge region diagonally (+x, -y).
            const float inside = uniform() * uniform() * uniform() * 1e-4f * offset;
            const glm::vec3 p(box_hi.x - inside, box_hi.y - inside * uniform(), box_lo.z + uniform());
            const glm::vec3 d = glm::normalize(glm::vec3(1.0f, -0.3f - 1.4f * uniform(), 0.2f * (uniform() - 0.5f)));
            const glm::vec3 o = p - 50.0f * d;
            if (!exact_hit(o, d, box_lo, box_hi)) continue;
            ++true_hits;
            ours_missed += !intersect_ray_box(o, d, box_lo, box_hi).hit;
            naive_missed += !naive_slab(o, d, box_lo, box_hi).hit;
        }
    }
    ASSERT_GT(true_hits, 100000);
    EXPECT_EQ(ours_missed, 0);
    EXPECT_GT(naive_missed, 0) << "the naive test should leak some rays just inside the edge";
}

// 10. A tiny box far from the origin: its extent is comparable to the rounding of o - bound.
//     Rays through its centre must hit it with t_near <= t_far.
TEST(RayBox, TinyBoxFarAway) {
    const glm::vec3 c(3.0e4f, -2.0e4f, 1.0e4f), half(1.0e-3f);
    int missed = 0;
    for (int k = 0; k < 200; ++k) {
        const glm::vec3 o(std::sin(float(k)) * 10.0f, std::cos(float(k)) * 10.0f, float(k % 7));
        missed += !intersect_ray_box(o, glm::normalize(c - o), c - half, c + half).hit;
    }
    EXPECT_EQ(missed, 0);
}

// 11. The shipping flags keep IEEE semantics: this file is built with the project's flags
//     (never -ffast-math), and infinities and NaN behave.
TEST(RayBox, IeeeSemanticsSurviveTheBuildFlags) {
    volatile float zero = 0.0f;
    EXPECT_TRUE(std::isinf(1.0f / zero));
    EXPECT_TRUE(std::signbit(1.0f / -zero));
    volatile float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(nan == nan);
#ifdef __FAST_MATH__
    FAIL() << "built with -ffast-math";
#endif
}

// Random rays: the interval [t_near, t_far] always lies in the box (to rounding), and rays
// between points inside the box always hit.
TEST(RayBox, RandomRaysAgreeWithPointMembership) {
    unsigned state = 12345u;
    auto uniform = [&] { state = state * 1664525u + 1013904223u; return (state >> 8) / float(1 << 24); };
    for (int k = 0; k < 10000; ++k) {
        const glm::vec3 o(uniform() * 4 - 2, uniform() * 4 - 2, uniform() * 4 - 2);
        const glm::vec3 inside(uniform(), uniform(), uniform());
        const glm::vec3 d = glm::normalize(inside - o);
        const auto hit = intersect_ray_box(o, d, lo, hi);
        ASSERT_TRUE(hit.hit);
        const glm::vec3 mid = o + 0.5f * (hit.t_near + hit.t_far) * d;
        for (int i = 0; i < 3; ++i) {
            EXPECT_GE(mid[i], -1e-5f);
            EXPECT_LE(mid[i], 1.0f + 1e-5f);
        }
    }
}
