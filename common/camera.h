// The orbit camera every chapter and the VTK benchmark share (docs/01_rays_and_boxes.md,
// "The camera").  It looks at the centre c of the volume's bounds from
//   c + d * (-sin a cos e, cos a cos e, sin e)     (a = azimuth, e = elevation)
// with view-up +z (orthogonalised), vertical field of view fov, and d = R / sin(fov / 2) where
// R is half the bounds' diagonal, so the bounding sphere just fills the view.
// So azimuth 0, elevation 0 looks from +y (the CT's face) towards -y, head up.
#pragma once

#include <glm/glm.hpp>

struct Ray {
    glm::dvec3 origin;     // world, mm
    glm::dvec3 direction;  // unit length
};

struct Camera {
    glm::dvec3 eye_mm;        // camera position, world
    glm::dvec3 forward;       // unit view direction
    glm::dvec3 right;         // unit, image +x
    glm::dvec3 up;            // unit, image up (row 0 is the top row)
    double tan_half_fov = 0;  // tan(vertical fov / 2)
    int width = 0;            // image size, pixels
    int height = 0;

    // The ray through the centre of pixel (x, y); y = 0 is the top row.
    Ray ray_through_pixel(int x, int y) const {
        const double aspect = double(width) / double(height);
        const double sx = (2.0 * (x + 0.5) / width - 1.0) * tan_half_fov * aspect;
        const double sy = (1.0 - 2.0 * (y + 0.5) / height) * tan_half_fov;
        return {eye_mm, glm::normalize(forward + sx * right + sy * up)};
    }

    // The inverse: where in the image a point p in front of the eye appears, in pixels, so that
    // ray_through_pixel(x, y) passes through p when p lands on (x, y) (pixel centres at whole
    // numbers).  `in_front` is false for p at or behind the eye's plane, which has no image.
    // In view coordinates (q.right, q.up, q.forward) of q = p - eye the image point is
    // x = a_x (q.right / q.forward) + b_x and y = a_y (q.up / q.forward) + b_y.
    struct ImageScale { double a_x, b_x, a_y, b_y; };
    ImageScale image_scale() const {
        const double aspect = double(width) / double(height);
        return {0.5 * width / (tan_half_fov * aspect), 0.5 * width - 0.5, -0.5 * height / tan_half_fov,
                0.5 * height - 0.5};
    }
    struct ImagePoint { double x, y; bool in_front; };
    ImagePoint pixel_of(glm::dvec3 p_mm) const {
        const glm::dvec3 q = p_mm - eye_mm;
        const double z = glm::dot(q, forward);
        if (!(z > 0.0)) return {0.0, 0.0, false};
        const ImageScale scale = image_scale();
        return {scale.a_x * glm::dot(q, right) / z + scale.b_x, scale.a_y * glm::dot(q, up) / z + scale.b_y, true};
    }
};

Camera orbit_camera(glm::dvec3 bounds_min_mm, glm::dvec3 bounds_max_mm, double azimuth_deg,
                    double elevation_deg, double fov_deg, int width, int height,
                    double distance_scale = 1.0);
