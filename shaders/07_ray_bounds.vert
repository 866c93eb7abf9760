#version 330 core
// Chapter 07's ray bounds (docs/07_gpu_raycaster.md, "Where each ray starts and stops"): chapter
// 06's eq. 6 drawn the GPU's way.  The surface of the region of cells the walk may sample (the
// faces between such a cell and one it skips, or the outside, merged into rectangles where they
// lie in one plane; ray_bounds_pass.cpp) as two triangles a rectangle: each pushed out by
// margin_voxels and widened by twice that on each side, so that the quads close around the region
// widened by margin_voxels, crossing at its edges.  No depth test and no culling:
// 07_ray_bounds.frag keeps per pixel the nearest and the farthest face.

layout(location = 0) in vec3 corner_voxel;   // a corner of a rectangle, voxel coordinates
layout(location = 1) in vec3 outward;        // margins it moves by: -1 or 1 across, -2 or 2 along it

uniform float margin_voxels;       // pushed out by this much, widened by twice it (ray_bounds_pass.h)
uniform vec3 spacing_mm;           // voxel coordinates -> world mm
uniform vec3 eye_mm;               // the camera, world mm (common/camera.h)
uniform vec3 forward;
uniform vec3 right;
uniform vec3 up;
uniform float tan_half_fov;
uniform float aspect;

out vec3 from_eye_mm;              // the face's point minus the eye, world mm

void main() {
    vec3 p_voxel = corner_voxel + margin_voxels * outward;
    from_eye_mm = p_voxel * spacing_mm - eye_mm;
    // The raycaster's pixel ray (07_raycast.frag) through this point, as a projection: the point
    // lands where right / forward = sx and up / forward = sy, i.e. at these clip coordinates.
    // z = 0 keeps only w > 0: the part in front of the eye.
    float ahead = dot(from_eye_mm, forward);
    gl_Position = vec4(dot(from_eye_mm, right) / (tan_half_fov * aspect), dot(from_eye_mm, up) / tan_half_fov, 0.0, ahead);
}
