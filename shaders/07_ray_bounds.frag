#version 330 core
// Chapter 07's ray bounds (docs/07_gpu_raycaster.md, "Where each ray starts and stops"): each
// fragment is where this pixel's ray crosses a face of the sampled region.  The target is
// blended with GL_MAX and cleared to (-3e38, -3e38), so per pixel it ends up holding
// (-t_first, t_last): the nearest and the farthest crossing, mm from the eye (docs/06, eq. 6).

in vec3 from_eye_mm;               // interpolated perspective-correctly: the point on the face

layout(location = 0) out vec2 bounds;

void main() {
    float t_mm = length(from_eye_mm);
    bounds = vec2(-t_mm, t_mm);
}
