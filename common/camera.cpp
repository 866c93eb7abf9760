#include "camera.h"

#include <cmath>

Camera orbit_camera(glm::dvec3 bounds_min_mm, glm::dvec3 bounds_max_mm, double azimuth_deg,
                    double elevation_deg, double fov_deg, int width, int height,
                    double distance_scale) {
    const glm::dvec3 centre = 0.5 * (bounds_min_mm + bounds_max_mm);
    const double radius = 0.5 * glm::length(bounds_max_mm - bounds_min_mm);
    const double a = glm::radians(azimuth_deg), e = glm::radians(elevation_deg);
    const double half_fov = 0.5 * glm::radians(fov_deg);
    const double distance = distance_scale * radius / std::sin(half_fov);

    Camera camera;
    // [exercise:orbit_eye] the camera's place on its orbit (docs/01, "The camera")
    camera.eye_mm = centre + distance * glm::dvec3(-std::sin(a) * std::cos(e),
                                                   std::cos(a) * std::cos(e), std::sin(e));
    // [/exercise:orbit_eye] stub: camera.eye_mm = centre + glm::dvec3(0.0, distance, 0.0);
    camera.forward = glm::normalize(centre - camera.eye_mm);
    // View-up +z, orthogonalised; looking straight down or up, fall back to +y.
    glm::dvec3 view_up(0.0, 0.0, 1.0);
    if (std::abs(glm::dot(view_up, camera.forward)) > 0.999999) view_up = {0.0, 1.0, 0.0};
    camera.right = glm::normalize(glm::cross(camera.forward, view_up));
    camera.up = glm::cross(camera.right, camera.forward);
    camera.tan_half_fov = std::tan(half_fov);
    camera.width = width;
    camera.height = height;
    return camera;
}
