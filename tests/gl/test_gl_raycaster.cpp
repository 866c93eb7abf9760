// Chapter 07's program against the CPU chapters, and its failure cases (docs/07_gpu_raycaster.md).
//
// CPU vs GPU: ch07 (GLSL on llvmpipe, through OSMesa) and ch02 / ch04 (C++) render the same scene
// (view, transfer function, step, --ert 0) to float EXRs, and every pixel is compared.  The two
// walk the same samples with the same arithmetic; what differs is rounding, and the tolerances
// below are derived from it (see "The tolerance" and docs/07, "CPU against GPU").  Views include
// ones nothing was tuned on (azimuth 37, elevation -23), an odd-sized volume, an anisotropic one
// and a camera inside the volume.
//
// The tests expect llvmpipe (VR_EXPECT_RENDERER=llvmpipe, unless set otherwise): the precision the
// tolerances rest on is llvmpipe's (tests/gl/test_gl_textures.cpp measures it).  A machine with
// no OSMesa context fails these tests with the program's message; nothing skips.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera.h"
#include "chapter_process.h"
#include "image.h"
#include "jitter.h"
#include "phantoms.h"
#include "preintegration.h"
#include "ray_box.h"
#include "ray_march.h"
#include "ring_energy.h"
#include "sampler.h"
#include "shading.h"
#include "transfer_function.h"
#include "volume_file.h"
#include "volume_source.h"

namespace {

const std::string kCh07 = CH07_PROGRAM;
const std::string kCh02 = CH02_PROGRAM;
const std::string kCh05 = CH05_PROGRAM;
const std::string kCranium = VR_CRANIUM_PATH;

class Ch07 : public ::testing::Test {
protected:
    void SetUp() override { setenv("VR_EXPECT_RENDERER", "llvmpipe", 0); }
};

// A file or folder a test writes, removed when the test ends.
struct Scratch {
    std::string path;
    explicit Scratch(std::string p) : path(std::move(p)) {}
    ~Scratch() { std::error_code error; std::filesystem::remove_all(path, error); }
};

// A copy of every file of shaders/ in `dir`, for VR_SHADER_DIR; then `edit_shader` replaces the
// first `from` in one of them by `to` (false if `from` is not there).
void copy_shaders(const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    for (const auto& file : std::filesystem::directory_iterator(VR_SHADER_SOURCE_DIR))
        std::filesystem::copy_file(file.path(), dir / file.path().filename());
}

bool edit_shader(const std::filesystem::path& file, const std::string& from, const std::string& to) {
    std::string text;
    {
        std::ifstream in(file);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t at = text.find(from);
    if (at == std::string::npos) return false;
    text.replace(at, from.size(), to);
    std::ofstream(file) << text;
    return true;
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

struct Difference {
    double max_abs = 0.0;   // over all pixels and channels
    double rms = 0.0;       // over all pixels and channels
    int x = 0, y = 0;       // where the maximum is
};

Difference difference(const Image& a, const Image& b) {
    Difference d;
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.rgba.size() != b.rgba.size()) { d.max_abs = INFINITY; return d; }
    double sum = 0.0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 4; ++c) {
                const double e = std::abs(double(a.at(x, y)[c]) - double(b.at(x, y)[c]));
                sum += e * e;
                if (e > d.max_abs) { d.max_abs = e; d.x = x; d.y = y; }
            }
    d.rms = std::sqrt(sum / (4.0 * double(a.rgba.size())));
    return d;
}

double lit_fraction(const Image& image) {
    std::size_t lit = 0;
    for (const glm::vec4& p : image.rgba) lit += (p.r + p.g + p.b) > 0.02f;
    return double(lit) / double(image.rgba.size());
}

// ---- the tolerance, pixel by pixel -------------------------------------------------------------
// Both programs take the same samples, entry + (k + 1/2) step, with the same float formulas, the
// same TransferTable and the same compositing order.  They differ only by rounding:
//  (a) the sample positions.  The CPU forms the ray in double, the GPU in float: the direction
//      differs by <= 4 ulp (normalize, divide by the spacing) = 2.4e-7 relative, i.e. by
//      2.4e-7 x 1100 = 2.6e-4 voxel at the far side of these scenes (the eye is <= 1100 voxels
//      away), and the entry point and step products add <= 1e-4: kPositionError = 5e-4 voxel
//      across the ray.  Where the ray meets its entry (exit) face at an angle theta, that moves
//      t_near (t_far), so every sample, along the ray by kPositionError / sin(theta).
//  (b) the texture unit: (p + 0.5) / dims and back adds ulp(dims) <= 3e-5 voxel (inside (a)); the
//      weights are float for R16 / R32F (test_gl_textures.cpp: < 1e-6 of the texel difference).
//  (c) the transfer function: an RGBA32F texture of the very same table entries, so no
//      quantisation; its coordinate's rounding, ulp(4096) = 2.4e-4 of an entry, is added below.
//      (An RGBA8 table would add up to 1/510 per sample, far more: that is why it is float.)
//  (d) arithmetic: each "over" step may round differently (FMA contraction): 2 ulp(1) a sample;
//      the residual step's opacity uses pow on the GPU, expm1/log1p on the CPU: 1e-6.
// A sample moved by at most dp on each axis changes a trilinear value by at most G dp, with
// G = sum_i max |v(..., x_i + 1, ...) - v(...)| over the voxels it and its neighbouring cells read
// (each partial derivative of a trilinear cell is a blend of its edge differences); so
//     e_k = G_k (kPositionError + shift),  shift = kPositionError (1/sin theta_near + 1/sin theta_far).
// MIP: the grey value (max - lo) / (hi - lo) moves by at most max_k e_k / (hi - lo).
// Composite: C = sum_k T_k c_k, A = 1 - prod_k (1 - a_k) (premultiplied c_k <= a_k).  Moving each
// (c_k, a_k) by at most d_k moves C by at most sum_k T_k 2 d_k, A by sum_k T_k d_k (first order),
// with d_k = S_k e_k + S_k / index_scale * 2.4e-4, S_k the table's steepest slope (per value
// unit, over the channels) between v_k - e_k and v_k + e_k.
// The RMS of |GPU - CPU| must then be at most the RMS of the per-pixel bounds.
// Pixels whose ray passes within 2 kPositionError of the box's edge may hit on one side and miss
// on the other (a MIP hit is opaque): those are counted and must be under 0.5% of the image.
// The tests print the worst ratio error / bound; a texel-centre mistake exceeds it by 100x
// (NaiveTexelCentresFailTheBound).
//
// Chapter 05's options (against ch05 with the same options; docs/07, "Chapter 05's options"):
//  * --jitter on: the offset is the same uint hash on both sides, exact (24 bits in a float), so
//    the samples sit at entry + (k + o) step on both and the bound above holds unchanged.
//  * --shade: a sample's output colour is a * shade(c, g).  Its classification moves as above
//    (d_k), and the shaded colour depends on C and a with gain <= ambient + diffuse + specular
//    = 1.2, so the colour term is (1 + 1.2) d_k.  The gradient g_i = (v(p + e_i) - v(p - e_i)) /
//    (span spacing_i) has two samples moved by e each, plus the texture's rounding (1e-6 of G)
//    and the texel-to-value map (1.2e-7 |v|max): |dg_i| <= 2 (G dp + r) / (span spacing_i).  The
//    unit normal then moves by |dn| <= min(2, 2 |dg| / |g|), the lit colour by <= (diffuse +
//    specular shininess) |dn| (d/dx x^s <= s on [0, 1]), the gate's weight by <= |dg| / floor;
//    pow on llvmpipe adds 1e-5.  The sum, times a_k, is added to the colour bound.
//  * --preintegrate: a segment reads the 2D table bilinearly at (s_front, s_back) with the same
//    float operations on both sides (texelFetch of the same RGBA32F entries), so it moves by
//    S_front e_front + S_back e_back, the table's steepest slopes along each axis over the
//    entries the two values can reach.  A shorter first / last segment of fraction r = l / d has
//    alpha' = 1 - (1 - a)^r, whose slope is at most F = max(1, r (1 - a_hi)^(r - 1)): such a
//    segment's alpha moves by F d, its colour by (F + 2) d.
constexpr double kPositionError = 5e-4;   // voxels

struct Scene {
    std::string name;
    std::string volume;                   // --volume
    std::string ray = "composite";        // composite (vs ch04) | max (vs ch02)
    int width = 160, height = 160;
    double azimuth = 0.0, elevation = 0.0, distance = 1.0, fov = 30.0;
    bool jitter = false, shade = false, preintegrate = false;   // chapter 05's options: against ch05

    bool chapter05() const { return jitter || shade || preintegrate; }
    std::vector<std::string> chapter05_options() const {
        std::vector<std::string> a = {"--jitter", jitter ? "on" : "off"};
        if (shade) a.push_back("--shade");
        if (preintegrate) a.push_back("--preintegrate");
        return a;
    }

    std::vector<std::string> args() const {
        std::vector<std::string> a = {"--volume", volume, "--width", std::to_string(width), "--height",
                                      std::to_string(height), "--azimuth", std::to_string(azimuth),
                                      "--elevation", std::to_string(elevation), "--distance",
                                      std::to_string(distance), "--fov", std::to_string(fov)};
        if (ray == "max") a = a + std::vector<std::string>{"--ray", "max"};
        else a = a + std::vector<std::string>{"--ert", "0"};
        return a;
    }
};

// For each voxel (i, j, k): G = G_x + G_y + G_z, G_i the largest difference between neighbours
// along axis i over voxels i-1 .. i+2 on each axis.  It bounds sum_i |dv/dx_i| for a trilinear
// sample in cell (i, j, k), or in a neighbouring cell where rounding may push it.
std::vector<float> local_gradient_bound(const Volume& volume) {
    const glm::ivec3 n = volume.dims;
    std::vector<float> total(volume.voxel_count(), 0.0f);
    for (int along = 0; along < 3; ++along) {
        std::vector<float> g(volume.voxel_count(), 0.0f);
        for (int k = 0; k < n.z; ++k)
            for (int j = 0; j < n.y; ++j)
                for (int i = 0; i < n.x; ++i) {
                    glm::ivec3 q(i, j, k);
                    if (++q[along] >= n[along]) continue;
                    g[volume.index(i, j, k)] = std::abs(volume.value(q.x, q.y, q.z) - volume.value(i, j, k));
                }
        for (int axis = 0; axis < 3; ++axis) {   // separable maximum over a window of 4
            std::vector<float> out(g.size());
            for (int k = 0; k < n.z; ++k)
                for (int j = 0; j < n.y; ++j)
                    for (int i = 0; i < n.x; ++i) {
                        const glm::ivec3 c(i, j, k);
                        float m = 0.0f;
                        for (int d = -1; d <= 2; ++d) {
                            glm::ivec3 q = c;
                            q[axis] = std::clamp(c[axis] + d, 0, n[axis] - 1);
                            m = std::max(m, g[volume.index(q.x, q.y, q.z)]);
                        }
                        out[volume.index(i, j, k)] = m;
                    }
            g.swap(out);
        }
        for (std::size_t v = 0; v < g.size(); ++v) total[v] += g[v];
    }
    return total;
}

// |d . n| / |d| for the face of the box a point on it lies on (1 when the camera is inside).
double sin_to_face(const Volume& volume, glm::vec3 p, glm::vec3 d, bool at_camera) {
    if (at_camera) return 1.0;
    int axis = 0;
    double nearest = INFINITY;
    for (int a = 0; a < 3; ++a) {
        const double to_face = std::min(std::abs(double(p[a])), std::abs(double(p[a]) - (volume.dims[a] - 1)));
        if (to_face < nearest) { nearest = to_face; axis = a; }
    }
    return std::max(std::abs(double(d[axis])) / double(glm::length(d)), 1e-3);
}

struct Bounds {
    std::vector<double> colour, alpha;   // per pixel; negative: a silhouette pixel (no bound)
    int silhouette = 0;
};

Bounds error_bounds(const Scene& scene, const Volume& volume) {
    const std::vector<float> gradient = local_gradient_bound(volume);
    const double smallest_spacing = std::min({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z});
    const float step_mm = float(0.5 * smallest_spacing);
    const TransferFunction tf = load_transfer_function(volume.type == VoxelType::int16 ? "ct-bone" : VR_TF_DIR "/phantom.tf");
    const TransferTable table(tf, step_mm, volume.value_min, volume.value_max, 4096);
    const double index_scale = double(table.rgba.size() - 1) / double(table.value_hi - table.value_lo);
    std::vector<double> entry_slope(table.rgba.size(), 0.0);   // per entry i: max over channels, per value unit
    for (std::size_t i = 0; i + 1 < table.rgba.size(); ++i)
        for (int c = 0; c < 4; ++c)
            entry_slope[i] = std::max(entry_slope[i], std::abs(double(table.rgba[i + 1][c] - table.rgba[i][c])) * index_scale);
    auto slope_over = [&](double v_lo, double v_hi) {   // S: the steepest slope over [v_lo, v_hi]
        const double last = double(table.rgba.size() - 1);
        const int first = int(std::clamp((v_lo - table.value_lo) * index_scale, 0.0, last)) - 1;
        const int end = int(std::clamp((v_hi - table.value_lo) * index_scale, 0.0, last)) + 1;
        double s = 0.0;
        for (int i = std::max(first, 0); i <= std::min(end, int(last)); ++i) s = std::max(s, entry_slope[std::size_t(i)]);
        return s;
    };
    const double window = volume.type == VoxelType::int16 ? 2000.0 : double(volume.value_max - volume.value_min);
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), scene.azimuth, scene.elevation,
                                       scene.fov, scene.width, scene.height, scene.distance);
    const glm::vec3 box_max(volume.dims - 1);
    const float grow = float(2.0 * kPositionError);
    std::vector<float> values(volume.voxel_count());   // the CPU's samples, for T_k
    for (std::size_t v = 0; v < values.size(); ++v) values[v] = visit_voxels(volume, [v](const auto* data) { return float(data[v]); });
    const VoxelGrid<float> grid(volume, values.data());
    auto gradient_near = [&](glm::vec3 p) {   // G of the cell p is in
        const glm::ivec3 cell = glm::clamp(glm::ivec3(glm::max(p, glm::vec3(0.0f))), glm::ivec3(0), volume.dims - 1);
        return double(gradient[volume.index(cell.x, cell.y, cell.z)]);
    };

    // --shade: chapter 05's constants, and the error of the lit colour per unit alpha (see above).
    ShadingSettings shading;
    shading.gradient_floor_per_mm = 1e-3f * (volume.value_max - volume.value_min) / float(smallest_spacing);
    const glm::vec3 spacing(volume.spacing_mm);
    const double value_rounding = 1.2e-7 * std::max(std::abs(double(volume.value_min)), std::abs(double(volume.value_max)));
    auto shading_error = [&](glm::vec3 p, double position_error) {
        const glm::vec3 g = gradient_per_mm(grid, p, Interpolation::linear, spacing);
        double dg_squared = 0.0;
        for (int axis = 0; axis < 3; ++axis) {
            glm::vec3 hi = p, lo = p;
            hi[axis] = std::fmin(p[axis] + 1.0f, grid.max_position[axis]);
            lo[axis] = std::fmax(p[axis] - 1.0f, 0.0f);
            const double span = double(hi[axis] - lo[axis]);
            if (!(span > 0.0)) continue;
            const double G = std::max({gradient_near(p), gradient_near(hi), gradient_near(lo)});
            const double dg = 2.0 * (G * position_error + 1e-6 * G + value_rounding) / (span * double(spacing[axis]));
            dg_squared += dg * dg;
        }
        const double dg = std::sqrt(dg_squared), g_length = double(glm::length(g));
        const double floor_per_mm = double(shading.gradient_floor_per_mm);
        if (g_length + dg <= floor_per_mm) return 0.0;   // unshaded on both sides
        const double dn = g_length > 0.0 ? std::min(2.0, 2.0 * dg / g_length) : 2.0;   // |n - n'|
        const double gate = g_length - dg < 2.0 * floor_per_mm ? std::min(1.0, dg / floor_per_mm) : 0.0;
        return double(shading.diffuse + shading.specular * shading.shininess) * dn + gate + 1e-5;
    };

    // --preintegrate: chapter 05's table, and its steepest slopes per value unit along front and back.
    const PreIntegrationTable preintegrated = scene.preintegrate
        ? PreIntegrationTable(tf, step_mm, volume.value_min, volume.value_max) : PreIntegrationTable();
    const int pre_n = preintegrated.entries;
    const double pre_index_scale = pre_n > 1 ? double(pre_n - 1) / double(preintegrated.value_hi - preintegrated.value_lo) : 1.0;
    auto segment_slopes = [&](float s_front, double e_front, float s_back, double e_back) {
        auto index_range = [&](double v_lo, double v_hi) {
            const double last = double(pre_n - 1);
            return glm::ivec2(std::max(0, int(std::clamp((v_lo - preintegrated.value_lo) * pre_index_scale, 0.0, last)) - 1),
                              std::min(pre_n - 2, int(std::clamp((v_hi - preintegrated.value_lo) * pre_index_scale, 0.0, last)) + 1));
        };
        const glm::ivec2 f = index_range(s_front - e_front, s_front + e_front);
        const glm::ivec2 b = index_range(s_back - e_back, s_back + e_back);
        glm::dvec2 slopes(0.0);
        for (int back = b.x; back <= b.y + 1; ++back)
            for (int front = f.x; front <= f.y + 1; ++front) {
                const glm::vec4& here = preintegrated.rgba[std::size_t(front) + std::size_t(pre_n) * std::size_t(back)];
                for (int c = 0; c < 4; ++c) {
                    if (front + 1 < pre_n)
                        slopes.x = std::max(slopes.x, std::abs(double(preintegrated.rgba[std::size_t(front + 1) + std::size_t(pre_n) * std::size_t(back)][c] - here[c])));
                    if (back + 1 < pre_n)
                        slopes.y = std::max(slopes.y, std::abs(double(preintegrated.rgba[std::size_t(front) + std::size_t(pre_n) * std::size_t(back + 1)][c] - here[c])));
                }
            }
        return slopes * pre_index_scale;
    };

    Bounds bounds;
    bounds.colour.assign(std::size_t(scene.width) * scene.height, 0.0);
    bounds.alpha = bounds.colour;
    for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
            const std::size_t pixel = std::size_t(y) * scene.width + x;
            const Ray world_ray = camera.ray_through_pixel(x, y);
            const glm::vec3 origin(world_ray.origin / volume.spacing_mm), direction(world_ray.direction / volume.spacing_mm);
            const bool in_grown = intersect_ray_box(origin, direction, glm::vec3(-grow), box_max + grow).hit;
            const bool in_shrunk = intersect_ray_box(origin, direction, glm::vec3(grow), box_max - grow).hit;
            if (in_grown != in_shrunk) {
                bounds.colour[pixel] = bounds.alpha[pixel] = -1.0;
                ++bounds.silhouette;
                continue;
            }
            const VoxelRay ray = voxel_ray(volume, world_ray);
            if (!ray.hit) continue;
            const glm::vec3 exit = ray.entry_voxel + ray.length_mm * ray.direction_voxel;
            const double shift = kPositionError * (1.0 / sin_to_face(volume, ray.entry_voxel, ray.direction_voxel, ray.t_near_mm <= 0.0f) +
                                                   1.0 / sin_to_face(volume, exit, ray.direction_voxel, false));
            const double position_error = kPositionError + shift;
            double transmittance = 1.0, colour_bound = 0.0, alpha_bound = 0.0, worst_value_error = 0.0;
            int samples = 0;
            const float offset = scene.jitter ? pixel_jitter(x, y) : 0.5f;   // chapter 05's, eq. 1
            auto value_error_at = [&](glm::vec3 p) {
                const double value_error = gradient_near(p) * position_error;
                worst_value_error = std::max(worst_value_error, value_error);
                return value_error;
            };
            auto add_shading = [&](glm::vec3 p, const glm::vec4& rgba) {   // --shade: the lighting's own error
                if (scene.shade) colour_bound += transmittance * double(rgba.a) * shading_error(p, position_error);
            };
            if (scene.preintegrate && scene.ray != "max") {   // march_segments, as chapter 05
                float s_front = grid.linear_in_box(ray.entry_voxel);
                double e_front = value_error_at(ray.entry_voxel);
                march_segments(ray, step_mm, offset, [&](glm::vec3 p, float length_mm) {
                    const float s_back = grid.linear_in_box(p);
                    const double e_back = value_error_at(p);
                    const glm::vec4 rgba = preintegrated.lookup(s_front, s_back, length_mm);
                    const glm::dvec2 slopes = segment_slopes(s_front, e_front, s_back, e_back);
                    const double d = slopes.x * e_front + slopes.y * e_back + (slopes.x + slopes.y) / pre_index_scale * 1e-5;
                    double factor = 1.0;   // F: a shorter segment's alpha' = 1 - (1 - a)^r
                    if (length_mm != step_mm) {
                        const double r = double(length_mm) / double(step_mm);
                        const double full_alpha = preintegrated.lookup(s_front, s_back).a;
                        const double a_hi = std::min(full_alpha + d, 1.0 - 1e-7);
                        factor = std::max(1.0, r * std::pow(1.0 - a_hi, r - 1.0));
                    }
                    colour_bound += transmittance * (factor + (scene.shade ? 2.2 : 2.0)) * d;
                    alpha_bound += transmittance * factor * d;
                    add_shading(p, rgba);
                    transmittance *= 1.0 - double(rgba.a);
                    s_front = s_back;
                    e_front = e_back;
                    ++samples;
                    return true;
                });
            } else {
                march_with_offset(ray, step_mm, offset, [&](glm::vec3 p, float length_mm) {
                    const double value_error = value_error_at(p);
                    ++samples;
                    if (scene.ray == "max") return true;
                    const float value = grid.linear_in_box(p);   // chapter 04's sample
                    const glm::vec4 rgba = length_mm < step_mm ? table.lookup_for_length(value, length_mm) : table.lookup(value);
                    const double slope = slope_over(value - value_error, value + value_error);
                    const double d = slope * value_error + slope / index_scale * 2.4e-4;
                    colour_bound += transmittance * (scene.shade ? 2.2 : 2.0) * d;   // shading's gain 1.2 on C, a
                    alpha_bound += transmittance * d;
                    add_shading(p, rgba);
                    transmittance *= 1.0 - double(rgba.a);
                    return true;
                });
            }
            const double arithmetic = samples * 2.0 * 1.1920929e-7 + 1e-6;   // (d)
            if (scene.ray == "max") {
                bounds.colour[pixel] = worst_value_error / window + arithmetic;
                bounds.alpha[pixel] = 0.0;
            } else {
                bounds.colour[pixel] = colour_bound + arithmetic;
                bounds.alpha[pixel] = alpha_bound + arithmetic;
            }
        }
    return bounds;
}

// Worst ratio |GPU - CPU| / bound over the pixels (silhouette pixels counted apart).
struct Check {
    double worst_ratio = 0.0;
    double max_abs = 0.0, rms = 0.0, rms_bound = 0.0;
    int x = 0, y = 0, silhouette = 0;
};

Check check_against_bounds(const Image& gpu, const Image& cpu, const Bounds& bounds) {
    Check check;
    check.silhouette = bounds.silhouette;
    const Difference d = difference(gpu, cpu);
    check.max_abs = d.max_abs;
    check.rms = d.rms;
    double bound_squares = 0.0;
    for (int y = 0; y < cpu.height; ++y)
        for (int x = 0; x < cpu.width; ++x) {
            const std::size_t pixel = std::size_t(y) * cpu.width + x;
            if (bounds.colour[pixel] < 0.0) { bound_squares += 4.0; continue; }   // silhouette: anything
            bound_squares += 3.0 * bounds.colour[pixel] * bounds.colour[pixel] + bounds.alpha[pixel] * bounds.alpha[pixel];
            for (int c = 0; c < 4; ++c) {
                const double error = std::abs(double(gpu.at(x, y)[c]) - double(cpu.at(x, y)[c]));
                const double bound = (c == 3 ? bounds.alpha[pixel] : bounds.colour[pixel]) + 1e-7;
                if (error / bound > check.worst_ratio) { check.worst_ratio = error / bound; check.x = x; check.y = y; }
            }
        }
    check.rms_bound = std::sqrt(bound_squares / (4.0 * double(cpu.rgba.size())));
    return check;
}

// Renders the scene with ch07 and with the CPU chapter (ch04 composite, ch02 MIP).
void render_both(const Scene& scene, Image& gpu, Image& cpu, const std::vector<std::string>& gpu_extra = {},
                 const std::vector<std::string>& cpu_extra = {}) {
#ifdef CH04_PROGRAM
    const std::string cpu_program = scene.ray == "max" ? kCh02 : std::string(CH04_PROGRAM);
#else
    ASSERT_EQ(scene.ray, "max") << "ch04_front_to_back is not built: the composite comparison needs it";
    const std::string cpu_program = kCh02;
#endif
    if (scene.chapter05()) {   // chapter 05's options: against chapter 05 with the same ones
        const std::vector<std::string> options = scene.chapter05_options();
        cpu = render_exr(kCh05, scene.args() + options + cpu_extra, scene.name + "_cpu");
        gpu = render_exr(kCh07, scene.args() + options + gpu_extra, scene.name + "_gpu");
        return;
    }
    cpu = render_exr(cpu_program, scene.args() + cpu_extra, scene.name + "_cpu");
    gpu = render_exr(kCh07, scene.args() + gpu_extra, scene.name + "_gpu");
}

void check_scene(const Scene& scene) {
    const Volume volume = open_volume(scene.volume);
    Image gpu, cpu;
    render_both(scene, gpu, cpu);
    const Bounds bounds = error_bounds(scene, volume);
    const Check check = check_against_bounds(gpu, cpu, bounds);
    std::printf("%s (%s): max |GPU - CPU| %.3g, RMS %.3g (bound %.3g); worst error / bound %.3f at (%d, %d); "
                "%d silhouette pixels; lit %.1f%%\n",
                scene.name.c_str(), scene.ray.c_str(), check.max_abs, check.rms, check.rms_bound, check.worst_ratio,
                check.x, check.y, check.silhouette, 100.0 * lit_fraction(cpu));
    EXPECT_LE(check.worst_ratio, 1.0) << scene.name << " at (" << check.x << ", " << check.y << ")";
    EXPECT_LE(check.rms, check.rms_bound) << scene.name;
    EXPECT_LE(check.silhouette, scene.width * scene.height / 200) << scene.name;
    EXPECT_GT(lit_fraction(cpu), 0.01) << scene.name << ": the scene should show something";
}

// ---- the scenes --------------------------------------------------------------------------------------
// The benchmark's view (front), one nothing was tuned on (azimuth 37, elevation -23), the camera
// inside the volume, an anisotropic phantom, an odd-sized volume from a file.
Scene ct(const std::string& name, const std::string& ray) { Scene s; s.name = name; s.volume = kCranium; s.ray = ray; return s; }
Scene untuned(Scene s) { s.azimuth = 37.0; s.elevation = -23.0; s.height = 120; return s; }
Scene inside(Scene s) { s.distance = 0.1; s.fov = 90.0; return s; }

// An odd-sized int16 volume (33 x 20 x 17, anisotropic spacing) written to a file: rows of 66
// bytes, so GL_UNPACK_ALIGNMENT matters, and the texel-centre rule on every axis.
std::string odd_volume_path() {
    const std::string path = test_output_path("odd_33x20x17.nrrd");
    Volume volume = make_volume("odd", glm::ivec3(33, 20, 17), glm::dvec3(1.1, 0.7, 1.9), VoxelType::int16);
    for (int k = 0; k < 17; ++k)
        for (int j = 0; j < 20; ++j)
            for (int i = 0; i < 33; ++i) {
                const double r = std::hypot(i - 16.0, j * 0.6 - 6.0, k - 8.0);
                volume.voxels<std::int16_t>()[volume.index(i, j, k)] =
                    std::int16_t(r < 7.0 ? 300 + 90 * ((i * 7 + j * 3 + k) % 11) : -1000 + 10 * (i % 5));
            }
    volume.update_value_range();
    write_nrrd(volume, path);
    return path;
}

Scene phantom(const std::string& name, const std::string& volume, const std::string& ray) {
    Scene s; s.name = name; s.volume = volume; s.ray = ray; return s;
}

TEST_F(Ch07, CompositeMatchesChapter04OnTheCtFront) { check_scene(ct("ct_front", "composite")); }
TEST_F(Ch07, CompositeMatchesChapter04OnTheCtUntunedView) { check_scene(untuned(ct("ct_untuned", "composite"))); }
TEST_F(Ch07, CompositeMatchesChapter04WithTheCameraInsideTheCt) { check_scene(inside(ct("ct_inside", "composite"))); }
TEST_F(Ch07, CompositeMatchesChapter04OnSheppLogan) { check_scene(untuned(phantom("shepp_logan", "shepp-logan:64", "composite"))); }
TEST_F(Ch07, CompositeMatchesChapter04OnAnAnisotropicPhantom) { check_scene(untuned(phantom("aniso", "aniso-sphere:33", "composite"))); }
TEST_F(Ch07, CompositeMatchesChapter04OnAnOddSizedVolume) {
    const Scratch file(odd_volume_path());
    check_scene(untuned(phantom("odd", file.path, "composite")));
}
TEST_F(Ch07, CompositeMatchesChapter04OnAnOddPhantomFromInside) { check_scene(inside(untuned(phantom("box_inside", "box:33", "composite")))); }

TEST_F(Ch07, MipMatchesChapter02OnTheCtFront) { check_scene(ct("ct_front_mip", "max")); }
TEST_F(Ch07, MipMatchesChapter02OnTheCtUntunedView) { check_scene(untuned(ct("ct_untuned_mip", "max"))); }
TEST_F(Ch07, MipMatchesChapter02WithTheCameraInsideTheCt) { check_scene(inside(ct("ct_inside_mip", "max"))); }
TEST_F(Ch07, MipMatchesChapter02OnAnAnisotropicPhantom) { check_scene(untuned(phantom("aniso_mip", "aniso-sphere:33", "max"))); }
TEST_F(Ch07, MipMatchesChapter02OnAnOddSizedVolume) {
    const Scratch file(odd_volume_path());
    check_scene(untuned(phantom("odd_mip", file.path, "max")));
}

// The bound is not loose enough to hide a real mistake: the texture coordinate p / dims (the half
// texel forgotten: every sample half a voxel off) breaks it many times over.
TEST_F(Ch07, NaiveTexelCentresFailTheBound) {
    const Scratch scratch(test_output_path("naive_shaders"));
    const std::filesystem::path dir = scratch.path;
    copy_shaders(dir);
    ASSERT_TRUE(edit_shader(dir / "07_raycast.frag", "(p_voxel + 0.5) * texel_size", "p_voxel * texel_size"));
    const Scene scene = untuned(phantom("naive", "shepp-logan:64", "composite"));
    setenv("VR_SHADER_DIR", dir.c_str(), 1);
    Image gpu, cpu;
    render_both(scene, gpu, cpu);
    unsetenv("VR_SHADER_DIR");
    const Check check = check_against_bounds(gpu, cpu, error_bounds(scene, open_volume(scene.volume)));
    std::printf("naive texel mapping: worst error / bound %.1f\n", check.worst_ratio);
    EXPECT_GT(check.worst_ratio, 10.0);
}

// ---- chapter 05's options, against chapter 05 (docs/07, "Chapter 05's options on the GPU") ------------
// The same bounds (see "The tolerance"), with the terms the options add.
Scene jittered(Scene s) { s.jitter = true; return s; }
Scene shaded(Scene s) { s.shade = true; return s; }
Scene preintegrated(Scene s) { s.preintegrate = true; return s; }

TEST_F(Ch07, JitterMatchesChapter05OnTheCt) { check_scene(jittered(untuned(ct("ct_jitter", "composite")))); }
TEST_F(Ch07, JitterMatchesChapter05OnSheppLogan) { check_scene(jittered(untuned(phantom("shepp_jitter", "shepp-logan:64", "composite")))); }
TEST_F(Ch07, JitteredMipMatchesChapter05OnTheCt) { check_scene(jittered(untuned(ct("ct_jitter_mip", "max")))); }
TEST_F(Ch07, ShadingMatchesChapter05OnTheCt) { check_scene(shaded(untuned(ct("ct_shade", "composite")))); }
TEST_F(Ch07, ShadingMatchesChapter05OnSheppLogan) { check_scene(shaded(untuned(phantom("shepp_shade", "shepp-logan:64", "composite")))); }
TEST_F(Ch07, ShadingMatchesChapter05OnAnAnisotropicPhantom) { check_scene(shaded(untuned(phantom("aniso_shade", "aniso-sphere:33", "composite")))); }
TEST_F(Ch07, PreIntegrationMatchesChapter05OnTheCt) { check_scene(preintegrated(untuned(ct("ct_pre", "composite")))); }
TEST_F(Ch07, PreIntegrationMatchesChapter05OnSheppLogan) { check_scene(preintegrated(untuned(phantom("shepp_pre", "shepp-logan:64", "composite")))); }
TEST_F(Ch07, AllThreeMatchChapter05OnTheCtFromInside) { check_scene(preintegrated(shaded(jittered(inside(ct("ct_all_inside", "composite")))))); }

// The bounds are not loose enough to hide a mistake in the new code: the jitter hashed with the
// row counted from the bottom (gl_FragCoord's), and central differences of texel values, not of
// HU (value_scale forgotten: on the CT's GL_R16 every gradient falls under the floor).
Check check_with_shader_edit(const Scene& scene, const std::string& from, const std::string& to) {
    const Scratch scratch(test_output_path("edited_shaders_" + scene.name));
    const std::filesystem::path dir = scratch.path;
    copy_shaders(dir);
    EXPECT_TRUE(edit_shader(dir / "07_raycast.frag", from, to)) << from;
    setenv("VR_SHADER_DIR", dir.c_str(), 1);
    Image gpu, cpu;
    render_both(scene, gpu, cpu);
    unsetenv("VR_SHADER_DIR");
    return check_against_bounds(gpu, cpu, error_bounds(scene, open_volume(scene.volume)));
}

TEST_F(Ch07, NaiveJitterAndShadingFailTheBound) {
    const Check rows = check_with_shader_edit(jittered(untuned(phantom("naive_jitter", "shepp-logan:64", "composite"))),
                                              "int(image_size.y) - 1 - int(gl_FragCoord.y)", "int(gl_FragCoord.y)");
    const Check texels = check_with_shader_edit(shaded(untuned(ct("naive_shade", "composite"))),
                                                "(value_at(hi) - value_at(lo))", "(sample_volume(hi) - sample_volume(lo))");
    std::printf("jitter by gl_FragCoord's row: worst error / bound %.1f; gradient of texels, not HU: %.1f\n",
                rows.worst_ratio, texels.worst_ratio);
    EXPECT_GT(rows.worst_ratio, 3.0);     // the bound (1) broken several times over
    EXPECT_GT(texels.worst_ratio, 3.0);
}

// ---- chapter 05's options do what they are for ---------------------------------------------------
// Jitter: chapter 05's "ring energy" (tests/stability, WoodGrainWithoutJitter) on the GPU.  sphere:64
// is 1 inside and 0 outside; a transfer function on its 0..1 transition is a thin translucent
// shell.  Seen along the axis through the box's front face at a 3 mm step, every ray samples at
// the same distances from the face, so the error (alpha against a 0.25 mm step) depends only on
// the distance from the image centre: concentric rings.  Averaged over each one-pixel annulus
// about the centre the rings survive and noise cancels; RMS over the annuli, weighted by pixels.
double ring_energy(const Image& image, const Image& reference) {
    RingEnergy rings(image.width);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (reference.at(x, y).a > 0.0f)   // through the shell only
                rings.add(x, y, double(image.at(x, y).a - reference.at(x, y).a));
    return rings.value();
}

TEST_F(Ch07, JitterTurnsWoodGrainIntoNoise) {
    const Scratch tf(test_output_path("gl_shell.tf"));
    std::ofstream(tf.path) << "unit_distance_mm 1\nopacity 0.05 0\nopacity 0.2 0.1\nopacity 0.8 0.1\n"
                              "opacity 0.95 0\ncolour 0 1 1 1\n";
    const std::vector<std::string> view = {"--volume", "sphere:64", "--tf", tf.path, "--width", "128", "--height", "128",
                                           "--azimuth", "0", "--elevation", "0", "--fov", "10", "--distance", "0.6",
                                           "--ert", "0"};
    const Image fine = render_exr(kCh07, view + std::vector<std::string>{"--step", "0.25"}, "grain_fine");
    const Image off = render_exr(kCh07, view + std::vector<std::string>{"--step", "3"}, "grain_off");
    const Image on = render_exr(kCh07, view + std::vector<std::string>{"--step", "3", "--jitter", "on"}, "grain_on");
    const double rings_off = ring_energy(off, fine), rings_on = ring_energy(on, fine);
    const double rms_off = difference(off, fine).rms, rms_on = difference(on, fine).rms;
    std::printf("shell at a 3 mm step: ring energy %.4f without jitter, %.4f with (per-pixel RMS %.4f, %.4f)\n",
                rings_off, rings_on, rms_off, rms_on);
    EXPECT_LT(rings_on, 0.5 * rings_off) << "jitter: the rings become noise";
    EXPECT_GT(lit_fraction(fine), 0.3) << "the shell should fill most of the image";
}

// Skipping stays exact with jitter: the cell boundaries follow the offset (k_end).
TEST_F(Ch07, SkippingEmptySpaceChangesNothingWithJitter) {
    for (const std::string ray : {"composite", "max"}) {
        const std::vector<std::string> args = untuned(ct("skip_jitter", ray)).args() + std::vector<std::string>{"--jitter", "on"};
        const Image on = render_exr(kCh07, args, "skip_jitter_on_" + ray);
        const Image off = render_exr(kCh07, args + std::vector<std::string>{"--skip", "off"}, "skip_jitter_off_" + ray);
        EXPECT_LE(difference(on, off).max_abs, 1e-6) << ray;
        EXPECT_GT(lit_fraction(on), 0.05) << ray;
    }
}

// Shading: box:24 is flat inside and outside the cube (zero gradients but at the faces: the
// zero-gradient pitfall, a NaN normal without the gate); Shepp-Logan has gradients everywhere.
// The lit image differs from the unlit one and stays finite and in [0, 1].
TEST_F(Ch07, ShadingLightsTheImageAndStaysFiniteAndInRange) {
    for (const std::string volume : {"box:24", "shepp-logan:48"}) {
        const std::vector<std::string> args = {"--volume", volume, "--width", "64", "--height", "48", "--azimuth", "25",
                                               "--elevation", "15"};
        const Image lit = render_exr(kCh07, args + std::vector<std::string>{"--shade"}, "shade_" + volume.substr(0, 3));
        const Image unlit = render_exr(kCh07, args, "unlit_" + volume.substr(0, 3));
        int bad = 0;
        for (const glm::vec4& p : lit.rgba)
            for (int c = 0; c < 4; ++c) bad += !(p[c] >= 0.0f && p[c] <= 1.0f);
        EXPECT_EQ(bad, 0) << volume;
        EXPECT_GT(difference(lit, unlit).max_abs, 0.05) << volume << ": shading must change the colours";
        EXPECT_LE(difference(lit, unlit).max_abs, 1.0) << volume;
    }
}

// Pre-integration: chapter 05's test on the GPU.  ramp:64 rises from 0 to 1 along x over 200 mm;
// a box transfer function on [0.45, 0.55] is a 20 mm slab of opacity 0.1 per mm.  Seen along x
// every central ray crosses the whole slab: alpha = 1 - 0.9^20.  At a 50 mm step the samples
// straddle it: post-classification misses it, pre-integration integrates it.
TEST_F(Ch07, PreIntegrationHoldsABoxTransferFunctionAtABigStep) {
    const Scratch tf(test_output_path("gl_box.tf"));
    std::ofstream(tf.path) << "unit_distance_mm 1\nopacity 0.45 0\nopacity 0.45 0.1\nopacity 0.55 0.1\n"
                              "opacity 0.55 0\ncolour 0 1 1 1\n";
    const std::vector<std::string> view = {"--volume", "ramp:64", "--tf", tf.path, "--width", "24", "--height", "24",
                                           "--azimuth", "90", "--elevation", "0", "--fov", "10", "--ert", "0"};
    auto alpha_error = [&](const std::vector<std::string>& extra) {
        const Image image = render_exr(kCh07, view + extra, "gl_box");
        double worst = 0.0;
        for (int y = 6; y < 18; ++y)        // central pixels: within 2 degrees of the axis
            for (int x = 6; x < 18; ++x) worst = std::max(worst, std::abs(double(image.at(x, y).a) - (1.0 - std::pow(0.9, 20.0))));
        return worst;
    };
    const double pre = alpha_error({"--step", "50", "--preintegrate"});
    const double post = alpha_error({"--step", "50"});
    std::printf("box slab at a 50 mm step on the GPU: alpha error %.4f pre-integrated, %.4f post-classified\n", pre, post);
    EXPECT_LT(pre, 0.02) << "pre-integration: the slab is integrated between samples";
    EXPECT_GT(post, 0.5) << "post-classification at a 50 mm step misses the 20 mm slab";
}

// ---- nearest reconstruction (texelFetch) -----------------------------------------------------------
// Nearest has no bound of the kind above: a sample within rounding of a tie between two voxels
// (x + 0.5 an integer) reads one voxel on the CPU and the other on the GPU, and the pixel jumps by
// that voxel difference.  Ties are rare (positions differ by ~1e-5 voxel, so about 1 sample in
// 3e4 is that close), so we require that at most 1% of the pixels differ by more than 1e-5 and
// that the rest agree; a wrong rounding rule (floor for round) moves every other sample and
// fails by far.
void check_nearest(const Scene& scene) {
    Image gpu, cpu_nearest;
    render_both(scene, gpu, cpu_nearest, {"--interp", "nearest"}, {"--interp", "nearest"});
    std::size_t differing = 0;
    ASSERT_EQ(gpu.rgba.size(), cpu_nearest.rgba.size());
    for (std::size_t n = 0; n < gpu.rgba.size(); ++n)
        for (int c = 0; c < 4; ++c)
            if (std::abs(gpu.rgba[n][c] - cpu_nearest.rgba[n][c]) > 1e-5f) { ++differing; break; }
    const double fraction = double(differing) / double(gpu.rgba.size());
    std::printf("%s (%s, nearest): %.3f%% of the pixels differ by more than 1e-5\n", scene.name.c_str(),
                scene.ray.c_str(), 100.0 * fraction);
    EXPECT_LE(fraction, 0.01) << scene.name;
    EXPECT_GT(lit_fraction(gpu), 0.01);
}

TEST_F(Ch07, NearestMatchesChapter04) { check_nearest(untuned(ct("ct_nearest", "composite"))); }
TEST_F(Ch07, NearestMipMatchesChapter02) { check_nearest(untuned(ct("ct_nearest_mip", "max"))); }

// llvmpipe runs each pixel's fragment once, whatever its thread count (--threads sets
// LP_NUM_THREADS): the image is the same to the bit.
TEST_F(Ch07, ThreadCountDoesNotChangeTheImage) {
    const std::vector<std::string> args = untuned(ct("threads", "composite")).args();
    const Image one = render_exr(kCh07, args + std::vector<std::string>{"--threads", "1"}, "threads_1");
    const Image three = render_exr(kCh07, args + std::vector<std::string>{"--threads", "3"}, "threads_3");
    EXPECT_EQ(difference(one, three).max_abs, 0.0);
}

// ---- skipping empty space leaves the image as it was ---------------------------------------------
// Only samples that cannot change the pixel are skipped, at unchanged positions: the images with
// and without skipping are equal to float rounding (the same arithmetic in another order: none).
TEST_F(Ch07, SkippingEmptySpaceChangesNothing) {
    for (const std::string ray : {"composite", "max"}) {
        const std::vector<std::string> args = untuned(ct("skip", ray)).args();
        const Image on = render_exr(kCh07, args, "skip_on_" + ray);
        const Image off = render_exr(kCh07, args + std::vector<std::string>{"--skip", "off"}, "skip_off_" + ray);
        const Difference d = difference(on, off);
        EXPECT_LE(d.max_abs, 1e-6) << ray;
        EXPECT_GT(lit_fraction(on), 0.05) << ray;
    }
}

// ---- ray bounds leave the image as it was ----------------------------------------------------------
// The walk runs only between the nearest and the farthest face of the sampled cells' surface on
// each ray (docs/07, "Where each ray starts and stops"): every sample left out lies in a cell the
// walk would skip, at unchanged positions, so the image is the same to the bit.  Views of the CT:
// untuned; from above (rays along the cells' faces); far off at a coarse step (a pixel wider than
// a voxel: a wider margin); with jitter.  ramp:64, where nearly every cell is sampled, close and
// from above: the eye 122 mm from the centre of the 200 mm cube, 106 mm above it and so outside,
// but the cube's two upper corners on its side reach 137 mm along the eye's direction, behind the
// eye's plane: faces cross that plane and are clipped.  Two
// phantoms, shaded and nearest.  And the benchmark's view 2 (512 x 512) at both steps, where quads
// that only met at the region's edges, at T-junctions, lost a pixel (ray_bounds_pass.h).  The line printed must say the bounds were taken; from inside the
// volume they are off (the CPU-against-GPU tests above look from inside).
TEST_F(Ch07, RayBoundsChangeNothing) {
    const std::vector<std::string> ct_view = {"--volume", kCranium, "--width", "160", "--height", "120"};
    const std::vector<std::vector<std::string>> cases = {
        ct_view + std::vector<std::string>{"--azimuth", "37", "--elevation", "-23"},
        ct_view + std::vector<std::string>{"--azimuth", "90", "--elevation", "89"},
        {"--volume", "ramp:64", "--width", "160", "--height", "120", "--azimuth", "0", "--elevation", "60", "--fov", "90",
         "--distance", "0.5"},
        ct_view + std::vector<std::string>{"--azimuth", "123", "--elevation", "11", "--step", "2.3", "--distance", "2"},
        ct_view + std::vector<std::string>{"--azimuth", "37", "--elevation", "-23", "--jitter", "on"},
        {"--volume", "shepp-logan:64", "--width", "96", "--height", "96", "--azimuth", "25", "--elevation", "15", "--shade"},
        {"--volume", "aniso-sphere:33", "--width", "96", "--height", "80", "--azimuth", "-70", "--elevation", "40",
         "--interp", "nearest"},
        {"--volume", kCranium, "--azimuth", "94.959", "--elevation", "-29.392"},
        {"--volume", kCranium, "--azimuth", "94.959", "--elevation", "-29.392", "--step", "1.0"}};
    for (const std::string ray : {"composite", "max"})
        for (std::size_t v = 0; v < cases.size(); ++v) {
            const std::vector<std::string> args = cases[v] + std::vector<std::string>{"--ray", ray};
            const std::string name = "bounds_" + ray + "_" + std::to_string(v);
            std::string output;
            const Image on = render_exr(kCh07, args, name + "_on", &output);
            EXPECT_NE(output.find("--ray-bounds on"), std::string::npos) << ray << ", case " << v << ": " << output;
            const Image off = render_exr(kCh07, args + std::vector<std::string>{"--ray-bounds", "off"}, name + "_off");
            EXPECT_EQ(difference(on, off).max_abs, 0.0) << ray << ", case " << v;
            EXPECT_GT(lit_fraction(on), 0.02) << ray << ", case " << v;   // not an empty picture
        }
}

// A camera inside the volume, and composite --preintegrate, take no bounds, and say so.
TEST_F(Ch07, RayBoundsAreOffWhereTheyDoNotHold) {
    for (const std::vector<std::string>& extra : {std::vector<std::string>{"--distance", "0.1", "--fov", "90"},
                                                  std::vector<std::string>{"--preintegrate"}}) {
        std::string output;
        render_exr(kCh07, std::vector<std::string>{"--volume", "box:24", "--width", "32", "--height", "32"} + extra,
                   "bounds_off_" + extra[0].substr(2), &output);
        EXPECT_NE(output.find("--ray-bounds off"), std::string::npos) << extra[0] << ": " << output;
    }
}

// The same check fails for bounds that are too tight: the surface drawn a voxel inside the
// sampled cells instead of a margin outside them.
TEST_F(Ch07, RayBoundsTooTightChangeThePicture) {
    const Scratch scratch(test_output_path("tight_bounds_shaders"));
    copy_shaders(scratch.path);
    ASSERT_TRUE(edit_shader(std::filesystem::path(scratch.path) / "07_ray_bounds.vert", "corner_voxel + margin_voxels * outward",
                            "corner_voxel - 1.0 * outward"));
    for (const std::string ray : {"composite", "max"}) {
        const std::vector<std::string> args = {"--volume", kCranium, "--ray", ray, "--width", "160", "--height", "120",
                                               "--azimuth", "37", "--elevation", "-23"};
        const Image off = render_exr(kCh07, args + std::vector<std::string>{"--ray-bounds", "off"}, "tight_off_" + ray);
        setenv("VR_SHADER_DIR", scratch.path.c_str(), 1);
        const Image tight = render_exr(kCh07, args, "tight_on_" + ray);
        unsetenv("VR_SHADER_DIR");
        std::size_t changed = 0;
        for (std::size_t n = 0; n < off.rgba.size(); ++n) changed += off.rgba[n] != tight.rgba[n];
        std::printf("bounds a voxel too tight (%s): %.2f%% of the pixels change\n", ray.c_str(),
                    100.0 * double(changed) / double(off.rgba.size()));
        EXPECT_GT(double(changed), 0.01 * double(off.rgba.size())) << ray;
    }
}

// ---- the size limit ----------------------------------------------------------------------------------
// Over GL_MAX_3D_TEXTURE_SIZE (here lowered to 17 through VR_MAX_3D_TEXTURE_SIZE) the volume is
// downsampled with a message, never a GL error and a black image: sphere:33 becomes sphere:17.
TEST_F(Ch07, AVolumeOverTheTextureLimitIsDownsampledWithAMessage) {
    const std::vector<std::string> view = {"--width", "96", "--height", "96", "--azimuth", "37", "--elevation", "-23",
                                           "--step", "3"};
    setenv("VR_MAX_3D_TEXTURE_SIZE", "17", 1);
    std::string output;
    const Image downsampled = render_exr(kCh07, std::vector<std::string>{"--volume", "sphere:33", "--ray", "max"} + view,
                                         "limit_17", &output);
    unsetenv("VR_MAX_3D_TEXTURE_SIZE");
    EXPECT_NE(output.find("over GL_MAX_3D_TEXTURE_SIZE 17: downsampled to 17 x 17 x 17"), std::string::npos) << output;
    const Image coarse = render_exr(kCh07, std::vector<std::string>{"--volume", "sphere:17", "--ray", "max"} + view, "sphere_17");
    EXPECT_LE(difference(downsampled, coarse).max_abs, 1e-6);
    EXPECT_GT(lit_fraction(downsampled), 0.1);
}

// The real limit of the driver (2048 on llvmpipe): a 2049 x 2 x 3 file.
TEST_F(Ch07, AVolumeOverTheDriversLimitRendersWithAMessage) {
    const Scratch file(test_output_path("long_2049x2x3.nrrd"));
    const std::string& path = file.path;
    Volume volume = make_volume("long", glm::ivec3(2049, 2, 3), glm::dvec3(0.1, 20.0, 20.0), VoxelType::uint16);
    for (std::size_t n = 0; n < volume.voxel_count(); ++n) volume.voxels<std::uint16_t>()[n] = std::uint16_t(1000 + n % 1000);
    volume.update_value_range();
    write_nrrd(volume, path);
    std::string output;
    const Image image = render_exr(kCh07, {"--volume", path, "--ray", "max", "--width", "64", "--height", "64"}, "long", &output);
    EXPECT_NE(output.find("over GL_MAX_3D_TEXTURE_SIZE"), std::string::npos) << output;
    EXPECT_GT(lit_fraction(image), 0.02);
}

// ---- failures are loud -------------------------------------------------------------------------------
// A shader with a syntax error (a broken copy through VR_SHADER_DIR): FILE:LINE: error, non-zero
// exit, no image.
TEST_F(Ch07, AShaderSyntaxErrorNamesTheFileAndLine) {
    const Scratch scratch(test_output_path("broken_shaders"));
    const std::filesystem::path dir = scratch.path;
    copy_shaders(dir);
    std::vector<std::string> lines;
    {
        std::ifstream in(dir / "07_raycast.frag");
        for (std::string line; std::getline(in, line);) lines.push_back(line);
    }
    std::size_t broken_line = 0;   // 1-based: the line of the table lookup's index
    for (std::size_t n = 0; n < lines.size() && broken_line == 0; ++n)
        if (lines[n].find("float u = ") != std::string::npos) broken_line = n + 1;
    ASSERT_GT(broken_line, 0u);
    lines[broken_line - 1] = "    this is not GLSL; " + lines[broken_line - 1];
    {
        std::ofstream out(dir / "07_raycast.frag");
        for (const auto& line : lines) out << line << "\n";
    }
    const std::string image = test_output_path("broken.png");
    setenv("VR_SHADER_DIR", dir.c_str(), 1);
    const ProgramResult result = run_program(kCh07, {"--volume", "sphere:16", "--out", image});
    unsetenv("VR_SHADER_DIR");
    EXPECT_NE(result.exit_code, 0) << result.output;
    const std::string where = (dir / "07_raycast.frag").string() + ":" + std::to_string(broken_line) + ":";
    EXPECT_NE(result.output.find(where), std::string::npos) << "expected " << where << " in:\n" << result.output;
    EXPECT_FALSE(std::filesystem::exists(image));
}

// VR_EXPECT_RENDERER names the renderer the tests' tolerances are for: another one is an error.
TEST_F(Ch07, AnUnexpectedRendererIsAnError) {
    const std::string image = test_output_path("renderer.png");
    setenv("VR_EXPECT_RENDERER", "NoSuchGpu", 1);
    const ProgramResult result = run_program(kCh07, {"--volume", "sphere:16", "--out", image});
    setenv("VR_EXPECT_RENDERER", "llvmpipe", 1);
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.output.find("VR_EXPECT_RENDERER=NoSuchGpu but GL_RENDERER is 'llvmpipe"), std::string::npos) << result.output;
    EXPECT_FALSE(std::filesystem::exists(image));
    const ProgramResult fine = run_program(kCh07, {"--volume", "sphere:16", "--out", image});
    EXPECT_EQ(fine.exit_code, 0) << fine.output;
    EXPECT_NE(fine.output.find("GL_RENDERER llvmpipe"), std::string::npos) << fine.output;
    std::filesystem::remove(image);
}

TEST_F(Ch07, BadOptionsAreOneLineErrors) {
    const std::string image = test_output_path("bad.png");
    const std::vector<std::vector<std::string>> cases = {
        {"--grey", "2000,0"}, {"--grey", "0,inf"}, {"--azimuth", "nan"}, {"--step", "1e-9"}, {"--window-frames", "3"}, {"--tf", "/no/such.tf"}, {"--volume", "/no/such.nrrd"},
        {"--ray", "sum"}, {"--window", "--frames", "3"}, {"--jitter", "maybe"}, {"--ray-bounds", "maybe"}};
    for (const auto& bad : cases) {
        const ProgramResult result = run_program(kCh07, std::vector<std::string>{"--volume", "sphere:16", "--out", image} + bad);
        EXPECT_NE(result.exit_code, 0) << bad[0];
        EXPECT_NE(result.output.find("error"), std::string::npos) << bad[0] << ": " << result.output;
        EXPECT_FALSE(std::filesystem::exists(image)) << bad[0];
    }
}

// ---- the window -------------------------------------------------------------------------------------
// --window under Xvfb (Mesa's GLX, llvmpipe again): 3 frames, the screenshot, exit; it must equal
// the headless image (same renderer, same shader, same float framebuffer).
TEST_F(Ch07, TheWindowRendersWhatHeadlessRenders) {
    const std::vector<std::string> args = {"--volume", kCranium, "--width", "200", "--height", "150", "--azimuth", "37",
                                           "--elevation", "-23"};
    const Image headless = render_exr(kCh07, args, "headless");
    const std::string path = test_output_path("window.exr");
    // Under the debug-asan preset, Mesa's GLX driver leaks 112 bytes in 2 allocations that
    // LeakSanitizer cannot attribute: the driver is unloaded at exit, so the stacks have no
    // symbols and no suppression can name them (docs/hardening.md, "Sanitizers").  This one
    // process runs without leak detection; ASan's other checks stay on, and the same rendering
    // code is leak-checked headless by every other test.  (Without ASan the variable is unused.)
    const char* asan_options = std::getenv("ASAN_OPTIONS");
    const std::string window_asan_options = "ASAN_OPTIONS=" + std::string(asan_options ? asan_options : "") +
                                            (asan_options && *asan_options ? ":" : "") + "detect_leaks=0";
    std::vector<std::string> window_args = std::vector<std::string>{window_asan_options, "xvfb-run", "-a", "-s",
                                                                    "-screen 0 1024x768x24", kCh07} + args;
    window_args = window_args + std::vector<std::string>{"--window", "--window-frames", "3", "--out", path};
    const ProgramResult result = run_program("env", window_args);
    ASSERT_EQ(result.exit_code, 0) << "xvfb-run " << kCh07 << " --window failed (is xvfb installed?):\n" << result.output;
    const Image window = read_image(path);
    const Difference d = difference(window, headless);
    EXPECT_LE(d.max_abs, 1e-6) << "window and headless differ at (" << d.x << ", " << d.y << ")";
    EXPECT_GT(lit_fraction(window), 0.05);
    std::filesystem::remove(path);
}

}  // namespace
