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

std::vector<FaceRectangle> merge_coplanar_faces(const std::vector<glm::ivec4>& faces, glm::ivec3 cell_dims) {
    // Per side and plane, the faces as a grid of cells_uv; each rectangle grows from the first
    // face not yet taken, along u as far as faces go on, then along v while whole rows of that
    // width do (greedy: not the fewest rectangles, but few, and every face in exactly one).
    // not_taken per cell and side: MacroCells::index(c) * 6 + face.
    const auto at = [&](glm::ivec3 c, int face) {
        return ((std::size_t(c.z) * std::size_t(cell_dims.y) + std::size_t(c.y)) * std::size_t(cell_dims.x) +
                std::size_t(c.x)) * 6 + std::size_t(face);
    };
    std::vector<std::uint8_t> not_taken(std::size_t(cell_dims.x) * std::size_t(cell_dims.y) * std::size_t(cell_dims.z) * 6, 0);
    for (const glm::ivec4& f : faces) not_taken[at(glm::ivec3(f), f.w)] = 1;
    std::vector<FaceRectangle> rectangles;
    for (const glm::ivec4& f : faces) {
        const glm::ivec3 first(f);
        if (!not_taken[at(first, f.w)]) continue;   // already in a rectangle
        const int axis = f.w / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
        const auto free_face = [&](int du, int dv) {
            glm::ivec3 c = first;
            c[u] += du;
            c[v] += dv;
            return c[u] < cell_dims[u] && c[v] < cell_dims[v] && not_taken[at(c, f.w)];
        };
        glm::ivec2 extent(1, 1);
        while (free_face(extent.x, 0)) ++extent.x;
        for (bool whole_row = true; whole_row; ) {
            for (int du = 0; du < extent.x && whole_row; ++du) whole_row = free_face(du, extent.y);
            if (whole_row) ++extent.y;
        }
        for (int dv = 0; dv < extent.y; ++dv)
            for (int du = 0; du < extent.x; ++du) {
                glm::ivec3 c = first;
                c[u] += du;
                c[v] += dv;
                not_taken[at(c, f.w)] = 0;
            }
        rectangles.push_back({first, f.w, extent});
    }
    return rectangles;
}

void upload_surface_mesh(const std::vector<FaceRectangle>& rectangles, const MacroCells& cells, glm::ivec3 dims,
                         SurfaceMesh& mesh) {
    struct Vertex { glm::vec3 corner_voxel, outward; };
    std::vector<Vertex> vertices;
    std::vector<GLuint> indices;
    vertices.reserve(4 * rectangles.size());
    indices.reserve(6 * rectangles.size());
    const float side = float(cells.cell_voxels);
    for (const FaceRectangle& rectangle : rectangles) {
        // The box of its cells, the last cells cut at the volume's; the face on `axis`, near or far.
        const int axis = rectangle.face / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
        glm::ivec3 cells_across(1);
        cells_across[u] = rectangle.cells_uv.x;
        cells_across[v] = rectangle.cells_uv.y;
        const glm::vec3 lo = glm::vec3(rectangle.first_cell) * side;
        const glm::vec3 hi = glm::min(lo + glm::vec3(cells_across) * side, glm::vec3(dims - 1));
        const bool far_side = rectangle.face & 1;
        const GLuint first = GLuint(vertices.size());
        // Pushed out by one margin, widened by two: at an edge of the region two rectangles cross
        // (ray_bounds_pass.h), for they need not meet there vertex to vertex.  So `outward` is not
        // a unit direction but the margins each corner moves by along each axis.
        for (int corner = 0; corner < 4; ++corner) {
            Vertex vertex;
            vertex.corner_voxel[axis] = far_side ? hi[axis] : lo[axis];
            vertex.outward[axis] = far_side ? 1.0f : -1.0f;
            vertex.corner_voxel[u] = corner & 1 ? hi[u] : lo[u];
            vertex.outward[u] = corner & 1 ? 2.0f : -2.0f;
            vertex.corner_voxel[v] = corner & 2 ? hi[v] : lo[v];
            vertex.outward[v] = corner & 2 ? 2.0f : -2.0f;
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
    const double reach = 4.0 * margin_voxels;   // twice the widening (two margins): clear of it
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
