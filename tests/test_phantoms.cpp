// The analytic phantoms, the built-in volume specs and the exact ray functionals the later chapters
// test against (../shared/reference/accuracy.md, sections 1-3).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "ground_truth.h"
#include "phantoms.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// A random unit vector (uniform on the sphere) and a random point in a cube, from a fixed seed.
glm::dvec3 random_direction(std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    return glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
}
glm::dvec3 random_point(std::mt19937_64& rng, double lo, double hi) {
    std::uniform_real_distribution<double> uniform(lo, hi);
    return {uniform(rng), uniform(rng), uniform(rng)};
}

// A ray from outside the phantom box through a random point near its centre, in world mm.
Ray random_ray_through_phantom(std::mt19937_64& rng, double spread_mm) {
    const glm::dvec3 target = glm::dvec3(100.0) + random_point(rng, -spread_mm, spread_mm);
    const glm::dvec3 direction = random_direction(rng);
    return {target - 300.0 * direction, direction};
}

// The ray's interval inside the phantom box [0, 200]^3 (it starts outside, 300 mm from a point
// inside, so it always enters).
Chord phantom_box_interval(const Ray& ray) {
    double t_in = -INFINITY, t_out = INFINITY;
    for (int axis = 0; axis < 3; ++axis) {
        double t0 = (0.0 - ray.origin[axis]) / ray.direction[axis];
        double t1 = (200.0 - ray.origin[axis]) / ray.direction[axis];
        if (t0 > t1) std::swap(t0, t1);
        t_in = std::max(t_in, t0);
        t_out = std::min(t_out, t1);
    }
    return {t_in, t_out};
}

double analytic_on_ray(AnalyticFunction f, const Ray& ray, double t) {
    return f(phantom_unit_from_world(ray.origin + t * ray.direction));
}

// Midpoint rule with n steps of the analytic function along the ray.
double midpoint_integral(AnalyticFunction f, const Ray& ray, double t_begin, double t_end, int n) {
    const double h = (t_end - t_begin) / n;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += analytic_on_ray(f, ray, t_begin + (i + 0.5) * h);
    return sum * h;
}

}  // namespace

// ---- Marschner-Lobb (accuracy.md section 1) -----------------------------------------------------

TEST(MarschnerLobb, CheckValuesOfTheReferenceTable) {
    EXPECT_NEAR(marschner_lobb_value({0, 0, 0}), 0.6, 1e-9);
    EXPECT_NEAR(marschner_lobb_value({0, 0, 1}), 0.2, 1e-9);
    EXPECT_NEAR(marschner_lobb_value({0, 0, -1}), 1.0, 1e-9);
    EXPECT_NEAR(marschner_lobb_value({1, 0, 0}), 0.6, 1e-9);
    EXPECT_NEAR(marschner_lobb_value({0.5, 0, 0}), 0.5046223450, 1e-9);
    EXPECT_NEAR(marschner_lobb_value({1, 1, 1}), 0.0334922293, 1e-9);
    EXPECT_NEAR(marschner_lobb_value({-1, -1, -1}), 0.8334922293, 1e-9);
}

TEST(MarschnerLobb, GradientMatchesCentralDifferences) {
    std::mt19937_64 rng(1);
    const double h = 1e-5;
    for (int n = 0; n < 1000; ++n) {
        const glm::dvec3 u = random_point(rng, -1.0, 1.0);
        const glm::dvec3 g = marschner_lobb_gradient(u);
        for (int axis = 0; axis < 3; ++axis) {
            glm::dvec3 e(0.0);
            e[axis] = h;
            const double difference =
                (marschner_lobb_value(u + e) - marschner_lobb_value(u - e)) / (2.0 * h);
            EXPECT_NEAR(g[axis], difference, 1e-6) << "axis " << axis << " at " << u.x << ","
                                                   << u.y << "," << u.z;
        }
    }
    // On the z axis (r = 0) the radial part vanishes; the gradient stays finite.
    const glm::dvec3 g0 = marschner_lobb_gradient({0, 0, 0.3});
    EXPECT_EQ(g0.x, 0.0);
    EXPECT_EQ(g0.y, 0.0);
    EXPECT_TRUE(std::isfinite(g0.z));
}

TEST(MarschnerLobb, RangeIsZeroToOne) {
    std::mt19937_64 rng(2);
    for (int n = 0; n < 100000; ++n) {
        const double v = marschner_lobb_value(random_point(rng, -1.0, 1.0));
        ASSERT_GE(v, -1e-12);
        ASSERT_LE(v, 1.0 + 1e-12);
    }
}

// ---- Shepp-Logan (accuracy.md section 2) --------------------------------------------------------

TEST(SheppLogan, TenEllipsoidsWithToftIntensities) {
    const auto& e = shepp_logan_ellipsoids();
    ASSERT_EQ(e.size(), 10u);
    EXPECT_EQ(e[0].A, 1.0);
    EXPECT_EQ(e[1].A, -0.8);
    EXPECT_EQ(e[2].A, -0.2);
    EXPECT_EQ(e[3].A, -0.2);
    for (int k = 4; k < 10; ++k) EXPECT_EQ(e[k].A, 0.1) << k;
}

TEST(SheppLogan, CentresRotateWithTheEllipsoid) {
    // "Consequences": the world centre is R^T c;
    // #3 = (0.2179, -0.0306, 0), #4 = (-0.1942, -0.1033, 0).
    const auto& e = shepp_logan_ellipsoids();
    const glm::dvec3 c3 = glm::transpose(e[2].R) * e[2].centre;
    const glm::dvec3 c4 = glm::transpose(e[3].R) * e[3].centre;
    EXPECT_NEAR(c3.x, 0.2179, 1e-4);
    EXPECT_NEAR(c3.y, -0.0306, 1e-4);
    EXPECT_NEAR(c3.z, 0.0, 1e-12);
    EXPECT_NEAR(c4.x, -0.1942, 1e-4);
    EXPECT_NEAR(c4.y, -0.1033, 1e-4);
    EXPECT_NEAR(c4.z, 0.0, 1e-12);
    // With theta = 0 the two z rotations add: ellipsoid 3 turns by -8 degrees, 4 by +28.
    EXPECT_NEAR(std::atan2(e[2].R[0][1], e[2].R[0][0]) * 180.0 / kPi, 8.0, 1e-9);
    EXPECT_NEAR(std::atan2(e[3].R[0][1], e[3].R[0][0]) * 180.0 / kPi, -28.0, 1e-9);
}

TEST(SheppLogan, SampledValuesAreTheFourExpectedOnes) {
    std::mt19937_64 rng(3);
    std::set<double> found;
    for (int n = 0; n < 200000; ++n) {
        const double v = shepp_logan_value(random_point(rng, -1.0, 1.0));
        bool known = false;
        for (double expected : {0.0, 0.2, 0.3, 1.0}) {
            if (std::abs(v - expected) <= 1e-12) {
                found.insert(expected);
                known = true;
            }
        }
        ASSERT_TRUE(known) << "unexpected value " << v;
    }
    EXPECT_EQ(found, (std::set<double>{0.0, 0.2, 0.3, 1.0}));
}

TEST(SheppLogan, VentriclesAreExactlyZeroButNotInNaiveFloat) {
    // Inside ellipsoids 1, 2 and 3 (or 4): 1 - 0.8 - 0.2.  Summed in tenths it is exactly 0; the
    // naive float sum gives -1.49e-8, which flips a transfer-function threshold at 0.
    const auto& e = shepp_logan_ellipsoids();
    for (int k : {2, 3}) {
        const glm::dvec3 centre = glm::transpose(e[k].R) * e[k].centre;
        EXPECT_EQ(shepp_logan_value(centre), 0.0) << "ellipsoid " << k + 1;
        const float naive = shepp_logan_value_naive_float(centre);
        EXPECT_LT(naive, 0.0f);
        EXPECT_NEAR(naive, -1.49e-8, 0.01e-8);
    }
    // Elsewhere the two agree to float rounding.
    EXPECT_EQ(shepp_logan_value({0, 0, 0}), 0.2);
    EXPECT_NEAR(shepp_logan_value_naive_float({0, 0, 0}), 0.2, 1e-7);
    EXPECT_EQ(shepp_logan_value({0, 0.35, -0.15}), 0.3);   // centre of ellipsoid 5
    EXPECT_EQ(shepp_logan_value({0, 0.9, 0}), 1.0);        // the skull, between 1 and 2
    EXPECT_EQ(shepp_logan_value({0.95, 0, 0}), 0.0);       // outside
}

// ---- built-in volume specs ----------------------------------------------------------------------

TEST(BuiltinVolumes, SpecsGiveNodeCentredGridsOfTheAnalyticFunction) {
    for (const std::string name :
         {"sphere", "shepp-logan", "marschner-lobb", "ramp", "box"}) {
        for (int n : {2, 9, 33}) {
            const std::string spec = name + ":" + std::to_string(n);
            SCOPED_TRACE(spec);
            ASSERT_TRUE(is_builtin_volume_spec(spec));
            const Volume v = make_builtin_volume(spec);
            EXPECT_EQ(v.name, spec);
            EXPECT_EQ(v.dims, glm::ivec3(n));
            EXPECT_EQ(v.type, VoxelType::float32);
            EXPECT_EQ(v.bytes.size(), v.voxel_count() * 4);
            for (int axis = 0; axis < 3; ++axis) {
                EXPECT_DOUBLE_EQ(v.spacing_mm[axis], 200.0 / (n - 1));
                EXPECT_EQ(v.bounds_min_mm()[axis], 0.0);
                EXPECT_NEAR(v.bounds_max_mm()[axis], 200.0, 1e-12);
            }
            const AnalyticFunction f = builtin_analytic_function(spec);
            ASSERT_NE(f, nullptr);
            float lo = INFINITY, hi = -INFINITY;
            for (int k = 0; k < n; ++k)
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) {
                        // Voxel i sits at u = -1 + 2 i / (n - 1), world i * spacing (phantoms.h).
                        const glm::dvec3 u(-1.0 + 2.0 * i / (n - 1), -1.0 + 2.0 * j / (n - 1),
                                           -1.0 + 2.0 * k / (n - 1));
                        const glm::dvec3 world = glm::dvec3(i, j, k) * v.spacing_mm;
                        ASSERT_NEAR(glm::length(phantom_unit_from_world(world) - u), 0.0, 1e-14);
                        const float expected = float(f(u));
                        ASSERT_EQ(v.value(i, j, k), expected) << i << "," << j << "," << k;
                        lo = std::min(lo, expected);
                        hi = std::max(hi, expected);
                    }
            EXPECT_EQ(v.value_min, lo);
            EXPECT_EQ(v.value_max, hi);
            EXPECT_GE(v.value_min, 0.0f);
            EXPECT_LE(v.value_max, 1.0f);
        }
    }
}

TEST(BuiltinVolumes, SimpleSignalsHaveTheirDefiningValues) {
    const Volume ramp = make_builtin_volume("ramp:5");
    for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(ramp.value(i, 3, 1), 0.25f * i);
    const Volume box = make_builtin_volume("box:5");  // nodes at -1, -0.5, 0, 0.5, 1
    EXPECT_EQ(box.value(1, 1, 1), 1.0f);             // |u_i| = 0.5: the boundary is inside
    EXPECT_EQ(box.value(2, 2, 2), 1.0f);
    EXPECT_EQ(box.value(0, 2, 2), 0.0f);
    const Volume sphere = make_builtin_volume("sphere:5");
    EXPECT_EQ(sphere.value(2, 2, 2), 1.0f);
    EXPECT_EQ(sphere.value(1, 2, 2), 1.0f);  // |u| = 0.5 < 0.75
    EXPECT_EQ(sphere.value(1, 1, 2), 1.0f);  // |u| = 0.707
    EXPECT_EQ(sphere.value(1, 1, 1), 0.0f);  // |u| = 0.866
    EXPECT_EQ(sphere_value({kSphereRadius, 0, 0}), 1.0);  // closed ball
}

TEST(BuiltinVolumes, AnisoSphereHasHalfTheSlicesOverTheSameBox) {
    for (auto [n, nz] : {std::pair{64, 32}, std::pair{9, 5}, std::pair{3, 2}, std::pair{2, 2}}) {
        const std::string spec = "aniso-sphere:" + std::to_string(n);
        SCOPED_TRACE(spec);
        const Volume v = make_builtin_volume(spec);
        EXPECT_EQ(v.dims, glm::ivec3(n, n, nz));
        EXPECT_DOUBLE_EQ(v.spacing_mm.x, 200.0 / (n - 1));
        EXPECT_DOUBLE_EQ(v.spacing_mm.y, 200.0 / (n - 1));
        EXPECT_DOUBLE_EQ(v.spacing_mm.z, 200.0 / (nz - 1));
        EXPECT_NEAR(v.bounds_max_mm().z, 200.0, 1e-12);
        EXPECT_EQ(builtin_analytic_function(spec), builtin_analytic_function("sphere"));
        for (int k = 0; k < nz; ++k) {
            const double c = -1.0 + 2.0 * (n / 2) / (n - 1);  // the middle node in x and y
            const glm::dvec3 u(c, c, -1.0 + 2.0 * k / (nz - 1));
            EXPECT_EQ(v.value(n / 2, n / 2, k), float(sphere_value(u))) << k;
        }
    }
}

TEST(BuiltinVolumes, BadSpecsThrowWithTheSpecInTheMessage) {
    for (const std::string spec : {"sphere:", "sphere", "sphere:abc", "sphere:0", "sphere:1",
                                   "sphere:5000", "sphere:64x", "sphere:-4", "sphere:+64",
                                   "sphere: 64", "sphere:99999999999999999999",
                                   "shepp-logan:1025"}) {
        SCOPED_TRACE(spec);
        EXPECT_TRUE(is_builtin_volume_spec(spec));  // so the user hears about the size, not a file
        try {
            make_builtin_volume(spec);
            ADD_FAILURE() << "no exception";
        } catch (const std::invalid_argument& error) {
            const std::string message = error.what();
            EXPECT_NE(message.find("'" + spec + "'"), std::string::npos) << message;
            EXPECT_NE(message.find("NAME:N"), std::string::npos) << message;
            EXPECT_NE(message.find("2 to 1024"), std::string::npos) << message;
        }
    }
    EXPECT_FALSE(is_builtin_volume_spec("spheres:64"));
    EXPECT_FALSE(is_builtin_volume_spec("data/cranium/cranium.nhdr"));
    EXPECT_FALSE(is_builtin_volume_spec(""));
    EXPECT_EQ(builtin_analytic_function("head.nrrd"), nullptr);
    EXPECT_THROW(make_builtin_volume("teapot:64"), std::invalid_argument);
    EXPECT_NO_THROW(make_builtin_volume("sphere:2"));
}

// ---- exact ray functionals (accuracy.md section 3) ----------------------------------------------

TEST(GroundTruth, SphereChordIsTwoRootRSquaredMinusBSquared) {
    std::mt19937_64 rng(4);
    const glm::dvec3 centre(100.0);
    const double r = kSphereRadius * kPhantomMmPerUnit;  // 75 mm
    int hits = 0;
    for (int n = 0; n < 2000; ++n) {
        const Ray ray = random_ray_through_phantom(rng, 100.0);
        // b: distance from the centre to the line.
        const glm::dvec3 to_centre = centre - ray.origin;
        const double along = glm::dot(to_centre, ray.direction);
        const double b = glm::length(to_centre - along * ray.direction);
        const auto chord = sphere_chord(ray);
        ASSERT_EQ(chord.has_value(), b < r) << "b = " << b;
        if (!chord) continue;
        ++hits;
        EXPECT_NEAR(chord->t_out - chord->t_in, 2.0 * std::sqrt(r * r - b * b), 1e-9);
        EXPECT_NEAR(0.5 * (chord->t_in + chord->t_out), along, 1e-9);
        for (double t : {chord->t_in, chord->t_out})
            EXPECT_NEAR(glm::length(ray.origin + t * ray.direction - centre), r, 1e-9);
    }
    EXPECT_GT(hits, 500);
}

TEST(GroundTruth, EllipsoidChordEndsLieOnTheSurface) {
    std::mt19937_64 rng(5);
    for (const Ellipsoid& e : shepp_logan_ellipsoids()) {
        const glm::dvec3 centre_mm = phantom_world_from_unit(glm::transpose(e.R) * e.centre);
        for (int n = 0; n < 200; ++n) {
            // Rays through points near the ellipsoid's centre always hit it.
            const glm::dvec3 target =
                centre_mm + 50.0 * e.semi * random_point(rng, -1.0, 1.0) / std::sqrt(3.0);
            const glm::dvec3 d = random_direction(rng);
            const Ray ray{target - 300.0 * d, d};
            const auto chord = ellipsoid_chord(e, ray);
            ASSERT_TRUE(chord.has_value());
            EXPECT_LT(chord->t_in, 300.0);
            EXPECT_GT(chord->t_out, 300.0);
            for (double t : {chord->t_in, chord->t_out}) {
                const glm::dvec3 u = phantom_unit_from_world(ray.origin + t * ray.direction);
                const glm::dvec3 q = (e.R * u - e.centre) / e.semi;
                EXPECT_NEAR(glm::dot(q, q), 1.0, 1e-9);
            }
        }
    }
}

TEST(GroundTruth, IntegralsMatchFineMidpointRule) {
    std::mt19937_64 rng(6);
    const int steps = 100000;
    for (const char* spec : {"sphere", "box", "shepp-logan", "ramp"}) {
        SCOPED_TRACE(spec);
        const AnalyticFunction f = builtin_analytic_function(spec);
        for (int n = 0; n < 6; ++n) {
            const Ray ray = random_ray_through_phantom(rng, 40.0);
            const Chord box = phantom_box_interval(ray);
            const double exact = exact_integral(spec, ray, box.t_in, box.t_out);
            const double numeric = midpoint_integral(f, ray, box.t_in, box.t_out, steps);
            // The midpoint rule errs by at most a step times the jump at each discontinuity
            // (accuracy.md section 3, "O(delta) per boundary"); a linear ramp it integrates
            // exactly.
            const double h = (box.t_out - box.t_in) / steps;
            const double tolerance = std::string(spec) == "ramp" ? 1e-9 : 20.0 * h;
            EXPECT_NEAR(exact, numeric, tolerance);
            if (std::string(spec) != "ramp") {
                EXPECT_GT(exact, 0.0);
            }
        }
    }
    // A ray along x through the centre: 150 mm of sphere, 100 mm of box, and the ramp's mean 0.5.
    const Ray axis{{-50.0, 100.0, 100.0}, {1.0, 0.0, 0.0}};
    EXPECT_NEAR(exact_integral("sphere:64", axis, 0.0, 400.0), 150.0, 1e-9);
    EXPECT_NEAR(exact_integral("box", axis, 0.0, 400.0), 100.0, 1e-9);
    EXPECT_NEAR(exact_integral("box", axis, 0.0, 150.0), 50.0, 1e-9);   // clipped
    EXPECT_NEAR(exact_integral("ramp", axis, 50.0, 250.0), 100.0, 1e-9);
}

TEST(GroundTruth, SampledMaximumConvergesToExactMaximumFromBelow) {
    std::mt19937_64 rng(7);
    const AnalyticFunction f = builtin_analytic_function("shepp-logan");
    for (int n = 0; n < 50; ++n) {
        const Ray ray = random_ray_through_phantom(rng, 80.0);
        const Chord box = phantom_box_interval(ray);
        const double exact = exact_max("shepp-logan", ray, box.t_in, box.t_out);
        double sampled = 0.0;
        for (double t = box.t_in; t <= box.t_out; t += 0.5)
            sampled = std::max(sampled, analytic_on_ray(f, ray, t));
        EXPECT_LE(sampled, exact + 1e-12);
    }
    // Through thick parts a fine step finds the exact maximum.  Along x through ellipsoid 5's
    // centre, kept inside ellipsoid 2 (x in [-40, 40] mm about the centre): 0.3, not the skull.
    const Ray ray{phantom_world_from_unit({-1.5, 0.35, -0.15}), {1.0, 0.0, 0.0}};
    const double t0 = 110.0, t1 = 190.0;  // u.x from -0.4 to 0.4
    EXPECT_EQ(exact_max("shepp-logan", ray, t0, t1), 0.3);
    double sampled = 0.0;
    for (double t = t0; t <= t1; t += 0.1) sampled = std::max(sampled, analytic_on_ray(f, ray, t));
    EXPECT_NEAR(sampled, 0.3, 1e-12);
    // Whole ray: the skull's 1.0 (accuracy.md section 2: MIP is 1.0 over ellipsoid 1).
    EXPECT_EQ(exact_max("shepp-logan", ray, 0.0, 300.0), 1.0);
    EXPECT_EQ(exact_max("sphere", ray, 0.0, 300.0), 1.0);
    EXPECT_EQ(exact_max("box", ray, 0.0, 300.0), 1.0);     // y = 0.35, z = -0.15: inside |u| <= .5
    EXPECT_EQ(exact_max("box", ray, 0.0, 40.0), 0.0);      // stops before the box
    EXPECT_NEAR(exact_max("ramp", ray, 60.0, 160.0), 0.5 * (1.0 + 0.1), 1e-12);
}

TEST(GroundTruth, SegmentsTileTheIntervalAndMatchTheValueAtMidpoints) {
    std::mt19937_64 rng(8);
    for (const char* spec : {"sphere", "box", "shepp-logan"}) {
        SCOPED_TRACE(spec);
        const AnalyticFunction f = builtin_analytic_function(spec);
        for (int n = 0; n < 200; ++n) {
            const Ray ray = random_ray_through_phantom(rng, 70.0);
            const Chord box = phantom_box_interval(ray);
            const auto segments = piecewise_constant_segments(spec, ray, box.t_in, box.t_out);
            ASSERT_FALSE(segments.empty());
            EXPECT_EQ(segments.front().t0, box.t_in);
            EXPECT_EQ(segments.back().t1, box.t_out);
            double integral = 0.0;
            for (std::size_t i = 0; i < segments.size(); ++i) {
                const PiecewiseSegment& s = segments[i];
                EXPECT_LT(s.t0, s.t1);
                if (i > 0) {
                    EXPECT_EQ(s.t0, segments[i - 1].t1);           // no gaps
                    EXPECT_NE(s.value, segments[i - 1].value);     // merged
                }
                if (s.t1 - s.t0 > 1e-6) {
                    EXPECT_NEAR(analytic_on_ray(f, ray, 0.5 * (s.t0 + s.t1)), s.value, 1e-12);
                }
                integral += s.value * (s.t1 - s.t0);
            }
            EXPECT_NEAR(integral, exact_integral(spec, ray, box.t_in, box.t_out), 1e-9);
        }
    }
    EXPECT_THROW(piecewise_constant_segments("marschner-lobb", Ray{}, 0.0, 1.0),
                 std::invalid_argument);
}

TEST(GroundTruth, SegmentsThroughTwoNestedEllipsoids) {
    // Along y at z = 0.35, above every inner feature: outside, skull, brain, skull, outside.
    const Ray ray{{100.0, -50.0, 135.0}, {0.0, 1.0, 0.0}};  // u = (0, -1.5 + t / 100, 0.35)
    const auto segments = piecewise_constant_segments("shepp-logan", ray, 0.0, 300.0);
    ASSERT_EQ(segments.size(), 5u);
    const double values[] = {0.0, 1.0, 0.2, 1.0, 0.0};
    for (int i = 0; i < 5; ++i) EXPECT_EQ(segments[i].value, values[i]) << i;
    // Ellipsoid 1 at z = 0.35: |y| <= 0.92 sqrt(1 - (0.35 / 0.81)^2); ellipsoid 2 likewise about
    // y = -0.0184 with b = 0.874, c = 0.78.
    const double y1 = 0.92 * std::sqrt(1.0 - (0.35 / 0.81) * (0.35 / 0.81));
    const double y2 = 0.874 * std::sqrt(1.0 - (0.35 / 0.78) * (0.35 / 0.78));
    EXPECT_NEAR(segments[1].t0, 150.0 - 100.0 * y1, 1e-9);
    EXPECT_NEAR(segments[2].t0, 150.0 + 100.0 * (-0.0184 - y2), 1e-9);
    EXPECT_NEAR(segments[3].t0, 150.0 + 100.0 * (-0.0184 + y2), 1e-9);
    EXPECT_NEAR(segments[4].t0, 150.0 + 100.0 * y1, 1e-9);
    const AnalyticFunction f = builtin_analytic_function("shepp-logan");
    for (const PiecewiseSegment& s : segments)
        EXPECT_EQ(analytic_on_ray(f, ray, 0.5 * (s.t0 + s.t1)), s.value);
}

TEST(GroundTruth, EmissionAbsorptionOfOneSegmentIsTheClosedForm) {
    const double tau = 0.03, length = 40.0;
    const glm::dvec3 c(0.9, 0.5, 0.1);
    const auto result = exact_emission_absorption(
        {{10.0, 10.0 + length, 1.0}}, [&](double) { return tau; }, [&](double) { return c; });
    const double alpha = 1.0 - std::exp(-tau * length);
    EXPECT_NEAR(result.alpha, alpha, 1e-15);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(result.colour[i], c[i] * alpha, 1e-15);

    // Two pieces: the back one is dimmed by the front one's transmittance.
    const auto two = exact_emission_absorption(
        {{0.0, 10.0, 1.0}, {10.0, 30.0, 2.0}}, [](double v) { return 0.05 * v; },
        [](double v) { return glm::dvec3(v, 0.0, 1.0); });
    const double a1 = 1.0 - std::exp(-0.5), a2 = 1.0 - std::exp(-2.0);
    EXPECT_NEAR(two.alpha, 1.0 - std::exp(-0.5) * std::exp(-2.0), 1e-15);
    EXPECT_NEAR(two.colour.x, 1.0 * a1 + std::exp(-0.5) * 2.0 * a2, 1e-15);
    EXPECT_NEAR(two.colour.z, a1 + std::exp(-0.5) * a2, 1e-15);

    // Transparent everywhere: nothing.
    const auto none = exact_emission_absorption(
        {{0.0, 100.0, 0.0}}, [](double) { return 0.0; }, [](double) { return glm::dvec3(1.0); });
    EXPECT_EQ(none.alpha, 0.0);
    EXPECT_EQ(none.colour, glm::dvec3(0.0));
}

TEST(GroundTruth, MarschnerLobbFirstCrossing) {
    // Down the z axis from above: rho = (1.5 - sin(pi z / 2)) / 2.5 there, so rho = 0.5 at
    // sin(pi z / 2) = 0.25, z = (2 / pi) asin(0.25).
    const Ray ray{{100.0, 100.0, 250.0}, {0.0, 0.0, -1.0}};
    const double z = 2.0 / kPi * std::asin(0.25);
    const double t = ml_first_crossing(ray, 50.0, 250.0);
    EXPECT_NEAR(t, 250.0 - phantom_world_from_unit({0, 0, z}).z, 1e-9);

    // Random rays: the value reaches iso at the crossing and stays below it on a fine grid before.
    std::mt19937_64 rng(9);
    int found = 0;
    for (int n = 0; n < 50; ++n) {
        const Ray r = random_ray_through_phantom(rng, 80.0);
        const Chord box = phantom_box_interval(r);
        const double hit = ml_first_crossing(r, box.t_in, box.t_out);
        if (!std::isfinite(hit)) continue;
        ++found;
        const glm::dvec3 u = phantom_unit_from_world(r.origin + hit * r.direction);
        EXPECT_GE(marschner_lobb_value(u), 0.5);
        if (hit > box.t_in) {
            const glm::dvec3 g = marschner_lobb_gradient(u);
            EXPECT_NEAR(marschner_lobb_value(u), 0.5, 1e-12 * (1.0 + glm::length(g)));
        }
        for (double s = box.t_in; s < hit - 1e-9; s += 0.1)
            EXPECT_LT(analytic_on_ray(marschner_lobb_value, r, s), 0.5);
    }
    EXPECT_GT(found, 25);
    // At z = 0.9, rho <= (1 - sin(0.45 pi) + 2 alpha) / 2.5 = 0.205 < 0.5: no crossing.
    const Ray high{phantom_world_from_unit({-1.0, 0.5, 0.9}), {1.0, 0.0, 0.0}};
    EXPECT_EQ(ml_first_crossing(high, 0.0, 200.0), INFINITY);
}
