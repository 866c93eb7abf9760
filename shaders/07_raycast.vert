#version 330 core
// Chapter 07, the GPU raycaster (docs/07_gpu_raycaster.md, "Proxy geometry").
// One triangle that covers the viewport: vertices (-1,-1), (3,-1), (-1,3) in clip space, made
// from gl_VertexID (no vertex buffer).  Every pixel runs 07_raycast.frag once; the fragment
// shader finds its own ray and the box, so no box geometry is drawn.
void main() {
    vec2 clip = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(clip, 0.0, 1.0);
}
