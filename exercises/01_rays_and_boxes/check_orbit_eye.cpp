// Exercise 01.orbit_eye (docs/01_rays_and_boxes.md, "Exercises"): the camera's place on its orbit,
//   eye = c + d (-sin a cos e, cos a cos e, sin e),   d = R / sin(fov / 2)   (docs/01, "The camera")
// checked for views all round the box, above and below it, and nearer or farther away.
#include <cmath>

#include <gtest/gtest.h>

#include "camera.h"

namespace {

struct View {
    double azimuth_deg, elevation_deg, fov_deg, distance_scale;
};

glm::dvec3 expected_eye(glm::dvec3 lo, glm::dvec3 hi, const View& v) {
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double radius = 0.5 * glm::length(hi - lo);
    const double d = v.distance_scale * radius / std::sin(0.5 * glm::radians(v.fov_deg));
    const double a = glm::radians(v.azimuth_deg), e = glm::radians(v.elevation_deg);
    return centre + d * glm::dvec3(-std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
}

}  // namespace

TEST(OrbitEye, FollowsAzimuthElevationAndDistance) {
    const glm::dvec3 lo(0.0, 0.0, 0.0), hi(244.0, 244.0, 160.5);   // the CT's box, mm
    const View views[] = {{0, 0, 30, 1},   {90, 0, 30, 1},  {180, 0, 30, 1}, {270, 0, 30, 1},
                          {30, 20, 30, 1}, {-45, -60, 45, 1}, {120, 75, 20, 2}, {10, 5, 60, 0.5}};
    for (const View& v : views) {
        const Camera camera = orbit_camera(lo, hi, v.azimuth_deg, v.elevation_deg, v.fov_deg, 64, 64,
                                           v.distance_scale);
        const glm::dvec3 want = expected_eye(lo, hi, v);
        EXPECT_NEAR(glm::length(camera.eye_mm - want), 0.0, 1e-9)
            << "azimuth " << v.azimuth_deg << " elevation " << v.elevation_deg << " fov " << v.fov_deg
            << " distance x" << v.distance_scale << ": eye at (" << camera.eye_mm.x << ", "
            << camera.eye_mm.y << ", " << camera.eye_mm.z << ") mm, expected (" << want.x << ", "
            << want.y << ", " << want.z << ")";
    }
}

TEST(OrbitEye, LooksAtTheCentreOfTheBox) {
    const glm::dvec3 lo(-10.0, 5.0, 0.0), hi(90.0, 55.0, 30.0);
    const Camera camera = orbit_camera(lo, hi, 70.0, 35.0, 30.0, 32, 32);
    const glm::dvec3 to_centre = glm::normalize(0.5 * (lo + hi) - camera.eye_mm);
    EXPECT_NEAR(glm::length(camera.forward - to_centre), 0.0, 1e-12);
    // Azimuth 70 degrees turns the camera from +y towards -x: it sits at x < centre.
    EXPECT_LT(camera.eye_mm.x, 0.5 * (lo.x + hi.x));
}
