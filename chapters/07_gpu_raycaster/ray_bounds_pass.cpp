#include "ray_bounds_pass.h"

#include <algorithm>

#include "gl_program.h"

std::vector<glm::ivec4> surface_faces(const MacroCells& cells, const std::vector<std::uint8_t>& sampled) {
    const glm::ivec3 n = cells.dims;
    std::vector<glm::ivec4> faces;
    for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y)
            for (int x = 0; x < n.x; ++x) {
                const glm::ivec3 c(x, y, z);
                if (!sampled[cells.index(c)]) continue;
                for (int axis = 0; axis < 3; ++axis)
                    for (int far_side = 0; far_side < 2; ++far_side) {
                        glm::ivec3 neighbour = c;
                        neighbour[axis] += far_side ? 1 : -1;
                        const bool outside = neighbour[axis] < 0 || neighbour[axis] >= n[axis];
                        if (outside || !sampled[cells.index(neighbour)]) faces.emplace_back(c, 2 * axis + far_side);
                    }
            }
    return faces;
}

void upload_surface_mesh(const std::vector<glm::ivec4>& faces, const MacroCells& cells, glm::ivec3 dims,
                         SurfaceMesh& mesh) {
    struct Vertex { glm::vec3 corner_voxel, outward; };
    std::vector<Vertex> vertices;
    std::vector<GLuint> indices;
    vertices.reserve(4 * faces.size());
    indices.reserve(6 * faces.size());
    const float side = float(cells.cell_voxels);
    for (const glm::ivec4& face : faces) {
        // The cell's box, the last cells cut at the volume's; the face on `axis`, near or far.
        const glm::vec3 lo = glm::vec3(glm::ivec3(face)) * side;
        const glm::vec3 hi = glm::min(lo + side, glm::vec3(dims - 1));
        const int axis = face.w / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
        const bool far_side = face.w & 1;
        const GLuint first = GLuint(vertices.size());
        for (int corner = 0; corner < 4; ++corner) {
            Vertex vertex;
            vertex.corner_voxel[axis] = far_side ? hi[axis] : lo[axis];
            vertex.outward[axis] = far_side ? 1.0f : -1.0f;
            vertex.corner_voxel[u] = corner & 1 ? hi[u] : lo[u];
            vertex.outward[u] = corner & 1 ? 1.0f : -1.0f;
            vertex.corner_voxel[v] = corner & 2 ? hi[v] : lo[v];
            vertex.outward[v] = corner & 2 ? 1.0f : -1.0f;
            vertices.push_back(vertex);
        }
        for (GLuint corner : {0u, 1u, 2u, 2u, 1u, 3u}) indices.push_back(first + corner);
    }
    if (mesh.vertex_buffer == 0) glGenBuffers(1, &mesh.vertex_buffer);
    if (mesh.index_buffer == 0) glGenBuffers(1, &mesh.index_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, mesh.vertex_buffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_COPY_WRITE_BUFFER, mesh.index_buffer);   // not ELEMENT_ARRAY: that belongs to a vertex array
    glBufferData(GL_COPY_WRITE_BUFFER, GLsizeiptr(indices.size() * sizeof(GLuint)), indices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
    mesh.index_count = GLsizei(indices.size());
    check_gl("uploading the surface of the sampled cells");
}

float ray_bounds_margin_voxels(const Camera& camera, const VolumeTexture& volume) {
    // The farthest corner of the volume's box from the eye, and one pixel's width there, mm.
    const glm::dvec3 box_mm = glm::dvec3(volume.dims - 1) * volume.spacing_mm;
    const glm::dvec3 far_corner = glm::mix(box_mm, glm::dvec3(0.0), glm::greaterThan(camera.eye_mm, 0.5 * box_mm));
    const double pixel_mm = 2.0 * glm::length(far_corner - camera.eye_mm) * camera.tan_half_fov / camera.height;
    const double voxel_mm = std::min({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z});
    return float(std::max(0.25, 0.1 * pixel_mm / voxel_mm));
}

bool ray_bounds_apply(const Camera& camera, const VolumeTexture& volume, float margin_voxels) {
    const glm::dvec3 eye_voxel = camera.eye_mm / volume.spacing_mm;
    const double reach = 2.0 * margin_voxels;   // twice the widening: clear of it
    return glm::any(glm::lessThan(eye_voxel, glm::dvec3(-reach))) ||
           glm::any(glm::greaterThan(eye_voxel, glm::dvec3(volume.dims - 1) + reach));
}

RayBoundsPass::RayBoundsPass(int width, int height) : width_(width), height_(height) {
    program_ = load_program("07_ray_bounds.vert", "07_ray_bounds.frag");
    glGenVertexArrays(1, &vertex_array_);
    create();
}

RayBoundsPass::~RayBoundsPass() {
    destroy();
    if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
    if (program_) glDeleteProgram(program_);
}

void RayBoundsPass::create() {
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG32F, width_, height_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);   // read by texelFetch only
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    check_gl("creating the ray-bounds framebuffer");
    check_framebuffer_complete("the ray bounds, RG32F", width_, height_);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RayBoundsPass::destroy() {
    if (framebuffer_) glDeleteFramebuffers(1, &framebuffer_);
    if (texture_) glDeleteTextures(1, &texture_);
    framebuffer_ = texture_ = 0;
}

void RayBoundsPass::resize(int width, int height) {
    if (width == width_ && height == height_) return;
    destroy();
    width_ = width;
    height_ = height;
    create();
}

void RayBoundsPass::draw(const SurfaceMesh& surface, const VolumeTexture& volume, const Camera& camera,
                         float margin_voxels) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width_, height_);
    const GLfloat nothing[4] = {-3.0e38f, -3.0e38f, 0.0f, 0.0f};   // no face on this pixel's ray
    glClearBufferfv(GL_COLOR, 0, nothing);

    glUseProgram(program_);
    auto location = [&](const char* name) { return glGetUniformLocation(program_, name); };
    glUniform1f(location("margin_voxels"), margin_voxels);
    glUniform3f(location("spacing_mm"), float(volume.spacing_mm.x), float(volume.spacing_mm.y), float(volume.spacing_mm.z));
    glUniform3f(location("eye_mm"), float(camera.eye_mm.x), float(camera.eye_mm.y), float(camera.eye_mm.z));
    glUniform3f(location("forward"), float(camera.forward.x), float(camera.forward.y), float(camera.forward.z));
    glUniform3f(location("right"), float(camera.right.x), float(camera.right.y), float(camera.right.z));
    glUniform3f(location("up"), float(camera.up.x), float(camera.up.y), float(camera.up.z));
    glUniform1f(location("tan_half_fov"), float(camera.tan_half_fov));
    glUniform1f(location("aspect"), float(double(camera.width) / double(camera.height)));

    GLint raycaster_vertex_array = 0;   // given back afterwards
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &raycaster_vertex_array);
    glBindVertexArray(vertex_array_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, surface.index_buffer);
    glBindBuffer(GL_ARRAY_BUFFER, surface.vertex_buffer);
    // SurfaceMesh's vertex, 07_ray_bounds.vert's locations: 0 corner_voxel, 1 outward.
    const GLsizei stride = 6 * sizeof(float);
    for (GLuint attribute : {0u, 1u}) {
        glEnableVertexAttribArray(attribute);
        glVertexAttribPointer(attribute, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(attribute * 3 * sizeof(float)));
    }
    glBindBuffer(GL_ARRAY_BUFFER, 0);

    glEnable(GL_BLEND);
    glBlendEquation(GL_MAX);   // per pixel the largest of -t (the nearest t) and of t (the farthest)
    glDrawElements(GL_TRIANGLES, surface.index_count, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBindVertexArray(GLuint(raycaster_vertex_array));
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    check_gl("drawing the ray bounds");
}
