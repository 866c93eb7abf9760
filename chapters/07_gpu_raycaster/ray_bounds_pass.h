// Chapter 06's ray bounds drawn the GPU's way (docs/07_gpu_raycaster.md, "Where each ray starts
// and stops"; docs/06, eq. 6).
//
// Where a ray first meets a cell the walk may sample, it crosses the surface of the region those
// cells make up: a face between such a cell and one that is skipped (or the outside); and where
// it last leaves one, the same.  So before the raycaster runs, that surface is drawn, its faces
// merged into rectangles where they lie in one plane, a quad per rectangle, into a GL_RG32F
// texture the size of the image, blended with GL_MAX: per pixel it then holds (-t_first, t_last),
// the nearest and the farthest crossing on the pixel's ray, mm from the eye, or (-3e38, -3e38)
// where the ray meets none.  The raycaster walks its cells only between the two
// (07_raycast.frag); every sample it leaves out lies in a cell it would have skipped, so the
// image stays the same.
//  * Each rectangle is pushed out by margin_voxels and widened by twice that on each side, so the
//    quads close around the region widened by margin_voxels with room to spare: at an edge of the
//    region two quads cross (by a margin past each other), and two neighbouring rectangles in one
//    plane overlap by four margins.  A sample the walk takes lies a margin deep inside, so its t
//    lies between the bounds with that much to spare, and its pixel's centre is covered though
//    the rasteriser rounds the corners (to 1/16 pixel or finer) - all but in principle where two
//    rectangles in one plane, seen within about a degree of edge-on, overlap on the screen by
//    less than that rounding.
//  * Why cross and not meet: a rasteriser leaves no gap between two triangles only where they
//    share an edge, vertex for vertex.  Merged rectangles do not: at an edge of the region one
//    rectangle's side can meet two of the other side's, a T-junction, and along it a pixel centre
//    can fall between the two by the rounding of the vertices.  Quads that only met there (widened
//    by one margin) lost one pixel of the benchmark's view 2 that way (docs/07, "Why cross and
//    not meet").
//  * With the eye inside the volume (or near enough that the widened region may hold it) the
//    argument fails: ray_bounds_apply says so, and the raycaster walks the whole ray.
// Chapter 06 draws the same bounds on the CPU from its border cells' rectangles (common/ray_bounds.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "camera.h"
#include "gl_context.h"
#include "macro_cells.h"
#include "volume_texture.h"

// The surface of the sampled cells (`sampled` per cell, as the shader's skip tests decide): per
// face the cell (x, y, z) and which face: 2 axis on the cell's near side, 2 axis + 1 on its far side.
std::vector<glm::ivec4> surface_faces(const MacroCells& cells, const std::vector<std::uint8_t>& sampled);

// The faces merged into rectangles: faces of one side (`face`, as above) in one plane that make
// up a rectangle of cells_uv cells along the two other axes, u = axis + 1 and v = axis + 2 (mod 3),
// from the face of first_cell.  On llvmpipe each triangle costs, whatever its size (docs/07,
// "Boxes or faces"); widened as they are, a rectangle covers what its faces' quads would.
struct FaceRectangle {
    glm::ivec3 first_cell;
    int face;
    glm::ivec2 cells_uv;
};
std::vector<FaceRectangle> merge_coplanar_faces(const std::vector<glm::ivec4>& faces, glm::ivec3 cell_dims);

// The rectangles as triangles for 07_ray_bounds.vert: four corners each (its position in voxels,
// the last cells cut at the volume's box, and the way the margin moves it) and six indices.
struct SurfaceMesh {
    GLuint vertex_buffer = 0, index_buffer = 0;   // created when 0
    GLsizei index_count = 0;
};
void upload_surface_mesh(const std::vector<FaceRectangle>& rectangles, const MacroCells& cells, glm::ivec3 dims,
                         SurfaceMesh& mesh);

// How far each face is pushed out, voxels: a quarter of a voxel, or a tenth of a pixel at the
// volume's far side where that is more (OpenGL's rasterisers round to 1/16 pixel or finer).
float ray_bounds_margin_voxels(const Camera& camera, const VolumeTexture& volume);

// Whether the bounds hold for this camera: false with the eye within four margins of the volume.
bool ray_bounds_apply(const Camera& camera, const VolumeTexture& volume, float margin_voxels);

class RayBoundsPass {
public:
    RayBoundsPass(int width, int height);   // loads shaders/07_ray_bounds.{vert,frag}
    ~RayBoundsPass();
    RayBoundsPass(const RayBoundsPass&) = delete;
    RayBoundsPass& operator=(const RayBoundsPass&) = delete;

    void resize(int width, int height);
    // Draws `surface` for `camera`; leaves the default framebuffer bound and blending off.
    void draw(const SurfaceMesh& surface, const VolumeTexture& volume, const Camera& camera, float margin_voxels);
    GLuint texture() const { return texture_; }   // per pixel (-t_first, t_last), mm

private:
    void create();
    void destroy();
    int width_ = 0, height_ = 0;
    GLuint program_ = 0, vertex_array_ = 0, framebuffer_ = 0, texture_ = 0;
};
