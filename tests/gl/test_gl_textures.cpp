// Chapter 07's GL conventions one by one, on a headless OSMesa context (docs/07_gpu_raycaster.md).
//
// Each test shows the naive way failing and the chapter's way holding: an integer texture with
// GL_LINEAR is incomplete and samples black; half floats round CT values; odd rows need
// GL_UNPACK_ALIGNMENT 1; voxel position p is read at (p + 0.5) / dims; the 1D transfer texture
// interpolates like TransferTable::lookup; a texture over GL_MAX_3D_TEXTURE_SIZE is an error
// unless downsampled.  Those are stability cases too (ctest -L stability; tests/gl/CMakeLists.txt).
// The filtering-precision test measures the premise of the CPU-vs-GPU tolerances
// (tests/gl/test_gl_raycaster.cpp): on llvmpipe R8 filters with 8-bit weights, R16 and R32F with
// float weights (accuracy.md s. 7).
//
// No test skips: a machine without an OSMesa context fails here, with the reason.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gl_context.h"
#include "gl_program.h"
#include "phantoms.h"
#include "ray_bounds_pass.h"
#include "render_target.h"
#include "sampler.h"
#include "transfer_function.h"
#include "volume_texture.h"

namespace {

const char* kVertex = R"(#version 330 core
void main() {
    vec2 clip = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(clip, 0.0, 1.0);
}
)";

// A context for the whole test, llvmpipe expected (the precision tests are about llvmpipe).
class GlTest : public ::testing::Test {
protected:
    void SetUp() override {
        setenv("VR_EXPECT_RENDERER", "llvmpipe", 0);
        context_ = std::make_unique<HeadlessContext>();   // throws (test fails) without OSMesa
        check_renderer("", false);
        glGenVertexArrays(1, &vertex_array_);
        glBindVertexArray(vertex_array_);
    }
    void TearDown() override { context_.reset(); }

    // Draws `fragment` (which writes `out vec4 result`) over an n x 1 target: fragment x gets
    // position x from the 1D RGBA32F texture `positions` at unit 1; the 3D texture is at unit 0.
    std::vector<glm::vec4> probe(const std::string& fragment, const std::vector<glm::vec4>& positions) {
        const GLuint program = build_program(kVertex, "probe.vert", fragment, "probe.frag");
        GLuint position_texture = 0;
        glGenTextures(1, &position_texture);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_1D, position_texture);
        glTexStorage1D(GL_TEXTURE_1D, 1, GL_RGBA32F, GLsizei(positions.size()));
        glTexSubImage1D(GL_TEXTURE_1D, 0, 0, GLsizei(positions.size()), GL_RGBA, GL_FLOAT, positions.data());
        glActiveTexture(GL_TEXTURE0);
        RenderTarget target(int(positions.size()), 1);
        target.bind();
        glUseProgram(program);
        glUniform1i(glGetUniformLocation(program, "volume_texture"), 0);
        glUniform1i(glGetUniformLocation(program, "positions"), 1);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        check_gl("probe draw");
        const Image image = target.read_image();
        glDeleteTextures(1, &position_texture);
        glDeleteProgram(program);
        return image.rgba;
    }

    std::unique_ptr<HeadlessContext> context_;
    GLuint vertex_array_ = 0;
};

const char* kProbeFloat = R"(#version 330 core
uniform sampler3D volume_texture;
uniform sampler1D positions;
out vec4 result;
void main() { result = textureLod(volume_texture, texelFetch(positions, int(gl_FragCoord.x), 0).xyz, 0.0); }
)";

GLuint make_texture_3d(GLenum internal_format, glm::ivec3 dims, GLenum format, GLenum type,
                       const void* texels, GLint filter) {
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_3D, texture);
    glTexStorage3D(GL_TEXTURE_3D, 1, internal_format, dims.x, dims.y, dims.z);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, dims.x, dims.y, dims.z, format, type, texels);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    check_gl("make_texture_3d");
    return texture;
}

// The pitfall (pitfalls.md, "16-bit integer textures with linear filtering"): GL_R16UI with
// GL_LINEAR is incomplete by the GL spec and samples as "(0, 0, 0, 1)" on Mesa (the value lost:
// red 0; Mesa's alpha is the bit pattern of 1.0f); NEAREST reads the value; the chapter's
// normalised GL_R16 filters linearly and maps back exactly.
TEST_F(GlTest, IntegerTextureWithLinearFilterIsIncompleteAndSamplesBlack) {
    const glm::ivec3 dims(4, 4, 4);
    const std::vector<std::uint16_t> texels(64, 1000);
    const std::vector<glm::vec4> at_centre = {glm::vec4(0.5f, 0.5f, 0.5f, 0.0f)};
    const std::string integer_probe = R"(#version 330 core
uniform usampler3D volume_texture;
uniform sampler1D positions;
out vec4 result;
void main() { result = vec4(texture(volume_texture, texelFetch(positions, int(gl_FragCoord.x), 0).xyz)); }
)";
    const GLuint r16ui_linear = make_texture_3d(GL_R16UI, dims, GL_RED_INTEGER, GL_UNSIGNED_SHORT, texels.data(), GL_LINEAR);
    const glm::vec4 black = probe(integer_probe, at_centre)[0];
    EXPECT_EQ(glm::vec3(black), glm::vec3(0.0f)) << "GL_R16UI + GL_LINEAR should be incomplete";

    const GLuint r16ui_nearest = make_texture_3d(GL_R16UI, dims, GL_RED_INTEGER, GL_UNSIGNED_SHORT, texels.data(), GL_NEAREST);
    EXPECT_EQ(probe(integer_probe, at_centre)[0].r, 1000.0f);

    const GLuint r16_linear = make_texture_3d(GL_R16, dims, GL_RED, GL_UNSIGNED_SHORT, texels.data(), GL_LINEAR);
    EXPECT_NEAR(probe(kProbeFloat, at_centre)[0].r * 65535.0f, 1000.0f, 1e-3f);
    const GLuint textures[] = {r16ui_linear, r16ui_nearest, r16_linear};
    glDeleteTextures(3, textures);
}

// Half floats (pitfalls.md 4): GL_R16F keeps 11 significant bits, so from 2048 HU on only even
// values exist and every odd one comes back 1 HU off (below 2048 whole numbers are exact; values
// rescaled to [0, 1] first would lose more); the chapter's normalised GL_R16 (value = t *
// value_scale + value_offset) gives every int16 value back, to float rounding.  All 4096 values of the CT's range, -1024 ... 3071, read at their texel centres.
TEST_F(GlTest, HalfFloatTextureRoundsHounsfieldUnitsAndR16KeepsThem) {
    const glm::ivec3 dims(64, 64, 1);
    Volume volume = make_volume("hu", dims, glm::dvec3(1.0), VoxelType::int16);
    std::vector<float> hu_as_float(volume.voxel_count());
    for (std::size_t n = 0; n < volume.voxel_count(); ++n) {
        volume.voxels<std::int16_t>()[n] = std::int16_t(int(n) - 1024);
        hu_as_float[n] = float(int(n) - 1024);
    }
    volume.update_value_range();
    std::vector<glm::vec4> texel_centres;
    for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) texel_centres.push_back(glm::vec4((i + 0.5f) / dims.x, (j + 0.5f) / dims.y, 0.5f, 0.0f));
    auto worst_hu_error = [&](const std::vector<glm::vec4>& read, float scale, float offset) {
        double worst = 0.0;
        for (std::size_t n = 0; n < read.size(); ++n)
            worst = std::max(worst, std::abs(double(read[n].r) * scale + offset - hu_as_float[n]));
        return worst;
    };
    // Naive: the values as half floats (the driver converts the floats on upload).
    const GLuint half = make_texture_3d(GL_R16F, dims, GL_RED, GL_FLOAT, hu_as_float.data(), GL_LINEAR);
    const double error_half = worst_hu_error(probe(kProbeFloat, texel_centres), 1.0f, 0.0f);
    glDeleteTextures(1, &half);
    // The chapter's upload.
    const VolumeTexture texture = upload_volume_texture(volume, TextureFormat::automatic);
    EXPECT_STREQ(texture.format_name, "GL_R16");
    const double error_r16 = worst_hu_error(probe(kProbeFloat, texel_centres), texture.value_scale, texture.value_offset);
    glDeleteTextures(1, &texture.texture);
    std::printf("largest error over -1024 ... 3071 HU: GL_R16F %.3g HU, GL_R16 %.3g HU\n", error_half, error_r16);
    EXPECT_GE(error_half, 1.0) << "half floats should round the values above 2048 HU to even numbers";
    EXPECT_LT(error_r16, 0.01) << "normalised 16-bit should give every value back";
}

// Odd widths (pitfalls.md 5): rows of 33 one-byte texels.  With the default GL_UNPACK_ALIGNMENT 4
// GL reads each row from a 36-byte boundary and the volume comes out sheared; with 1 it is exact.
TEST_F(GlTest, UnpackAlignmentOneKeepsOddRowsInPlace) {
    const glm::ivec3 dims(33, 5, 3);
    Volume volume = make_volume("odd", dims, glm::dvec3(1.0), VoxelType::uint8);
    for (int k = 0; k < dims.z; ++k)
        for (int j = 0; j < dims.y; ++j)
            for (int i = 0; i < dims.x; ++i)
                volume.voxels<std::uint8_t>()[volume.index(i, j, k)] = std::uint8_t((i + 7 * j + 13 * k) % 251);
    volume.update_value_range();
    std::vector<glm::vec4> voxel_centres;
    for (int k = 0; k < dims.z; ++k)
        for (int j = 0; j < dims.y; ++j)
            for (int i = 0; i < dims.x; ++i)
                voxel_centres.push_back(glm::vec4((glm::vec3(i, j, k) + 0.5f) / glm::vec3(dims), 0.0f));
    auto mismatches = [&](const std::vector<glm::vec4>& read) {
        int wrong = 0;
        for (std::size_t n = 0; n < read.size(); ++n)
            wrong += std::lround(read[n].r * 255.0f) != volume.voxels<std::uint8_t>()[n];
        return wrong;
    };
    // Naive: alignment 4 (the buffer padded so that GL's longer reads stay inside it).
    std::vector<std::uint8_t> padded(volume.bytes.begin(), volume.bytes.end());
    padded.resize(std::size_t(36) * dims.y * dims.z);
    GLuint naive = 0;
    glGenTextures(1, &naive);
    glBindTexture(GL_TEXTURE_3D, naive);
    glTexStorage3D(GL_TEXTURE_3D, 1, GL_R8, dims.x, dims.y, dims.z);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, 0, dims.x, dims.y, dims.z, GL_RED, GL_UNSIGNED_BYTE, padded.data());
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    check_gl("naive upload");
    const int sheared = mismatches(probe(kProbeFloat, voxel_centres));
    std::printf("alignment 4: %d of %zu texels wrong\n", sheared, voxel_centres.size());
    EXPECT_GT(sheared, 300) << "alignment 4 should shear a 33-wide volume";
    glDeleteTextures(1, &naive);

    const VolumeTexture texture = upload_volume_texture(volume, TextureFormat::automatic);
    EXPECT_STREQ(texture.format_name, "GL_R8");
    EXPECT_EQ(mismatches(probe(kProbeFloat, voxel_centres)), 0);
    glDeleteTextures(1, &texture.texture);
}

// Texel centres (accuracy.md s. 7): position p (voxel coordinates) at (p + 0.5) / dims gives the
// CPU's trilinear value (common/sampler.h) to float precision; the naive p / (dims - 1) is off by
// up to half a voxel.
TEST_F(GlTest, TexelCentresGiveTheCpuSamplersValues) {
    const glm::ivec3 dims(9, 7, 5);
    Volume volume = make_volume("random", dims, glm::dvec3(1.0), VoxelType::float32);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (std::size_t n = 0; n < volume.voxel_count(); ++n) volume.voxels<float>()[n] = unit(rng);
    volume.update_value_range();
    const VoxelGrid<float> grid(volume, volume.voxels<float>());
    std::vector<glm::vec3> points;
    std::vector<glm::vec4> centred, naive;
    for (int n = 0; n < 256; ++n) {
        const glm::vec3 p = glm::vec3(unit(rng), unit(rng), unit(rng)) * glm::vec3(dims - 1);
        points.push_back(p);
        centred.push_back(glm::vec4((p + 0.5f) / glm::vec3(dims), 0.0f));
        naive.push_back(glm::vec4(p / glm::vec3(dims - 1), 0.0f));
    }
    const VolumeTexture texture = upload_volume_texture(volume, TextureFormat::automatic);
    const std::vector<glm::vec4> gpu = probe(kProbeFloat, centred);
    const std::vector<glm::vec4> gpu_naive = probe(kProbeFloat, naive);
    float worst = 0.0f, worst_naive = 0.0f;
    for (std::size_t n = 0; n < points.size(); ++n) {
        worst = std::max(worst, std::abs(gpu[n].r - grid.linear(points[n])));
        worst_naive = std::max(worst_naive, std::abs(gpu_naive[n].r - grid.linear(points[n])));
    }
    EXPECT_LT(worst, 1e-5f);        // float weights (R32F on llvmpipe): rounding only
    EXPECT_GT(worst_naive, 0.05f);  // values in [0, 1]: half a voxel off shows
    glDeleteTextures(1, &texture.texture);
}

// The premise of the tolerances: how exactly the texture unit interpolates between two texels
// 0 and 1 (the full range), at 1024 fractions f.  llvmpipe's R8 path works in 8-bit fixed point:
// weights rounded to 1/256 (off by up to 1/512) and an 8-bit result (off by up to 1/510 more);
// R16 and R32F use float weights and a float result.
TEST_F(GlTest, FilterWeightPrecisionOnLlvmpipe) {
    std::vector<glm::vec4> positions;
    for (int n = 0; n < 1024; ++n) positions.push_back(glm::vec4((0.5f + float(n) / 1023.0f) / 2.0f, 0.5f, 0.5f, 0.0f));
    auto worst_error = [&](GLenum internal_format, GLenum type, const void* texels) {
        const GLuint texture = make_texture_3d(internal_format, glm::ivec3(2, 1, 1), GL_RED, type, texels, GL_LINEAR);
        const std::vector<glm::vec4> read = probe(kProbeFloat, positions);
        double worst = 0.0;
        for (int n = 0; n < 1024; ++n) worst = std::max(worst, std::abs(double(read[n].r) - n / 1023.0));
        glDeleteTextures(1, &texture);
        return worst;
    };
    const std::uint8_t r8[] = {0, 255};
    const std::uint16_t r16[] = {0, 65535};
    const float r32f[] = {0.0f, 1.0f};
    const double error_r8 = worst_error(GL_R8, GL_UNSIGNED_BYTE, r8);
    const double error_r16 = worst_error(GL_R16, GL_UNSIGNED_SHORT, r16);
    const double error_r32f = worst_error(GL_R32F, GL_FLOAT, r32f);
    std::printf("filter weight error (fraction of the texel difference): R8 %.3g, R16 %.3g, R32F %.3g\n",
                error_r8, error_r16, error_r32f);
    EXPECT_GT(error_r8, 1.0 / 512.0);                  // visibly quantised ...
    EXPECT_LE(error_r8, 1.0 / 512.0 + 1.0 / 510.0);    // ... in weight and result
    EXPECT_LT(error_r16, 1e-6);                  // float weights: ~2^-23
    EXPECT_LT(error_r32f, 1e-6);
}

// The transfer function as a 1D texture (volume_texture.h): read at (u + 0.5) / N with
// u = (value - lo) (N - 1) / (hi - lo), it returns TransferTable::lookup(value); the naive
// u / (N - 1) is off by up to half an entry (and clamps differently at the ends).
TEST_F(GlTest, TransferTextureInterpolatesLikeTheTable) {
    const TransferTable table(load_transfer_function("ct-bone"), 0.4785156f, -1024.0f, 3071.0f, 64);
    const GLuint texture = upload_transfer_texture(table);
    const float index_scale = float(table.rgba.size() - 1) / (table.value_hi - table.value_lo);
    std::vector<float> values;
    std::vector<glm::vec4> centred, naive;
    for (int n = 0; n < 512; ++n) {
        const float value = -1200.0f + 4400.0f * float(n) / 511.0f;   // past both ends too
        const float u = (value - table.value_lo) * index_scale;
        values.push_back(value);
        centred.push_back(glm::vec4((u + 0.5f) / float(table.rgba.size()), 0, 0, 0));
        naive.push_back(glm::vec4(u / float(table.rgba.size() - 1), 0, 0, 0));
    }
    const std::string probe_1d = R"(#version 330 core
uniform sampler1D volume_texture;
uniform sampler1D positions;
out vec4 result;
void main() { result = textureLod(volume_texture, texelFetch(positions, int(gl_FragCoord.x), 0).x, 0.0); }
)";
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_1D, texture);
    const std::vector<glm::vec4> gpu = probe(probe_1d, centred);
    glBindTexture(GL_TEXTURE_1D, texture);
    const std::vector<glm::vec4> gpu_naive = probe(probe_1d, naive);
    float worst = 0.0f, worst_naive = 0.0f;
    for (std::size_t n = 0; n < values.size(); ++n) {
        const glm::vec4 expected = table.lookup(values[n]);
        for (int c = 0; c < 4; ++c) {
            worst = std::max(worst, std::abs(gpu[n][c] - expected[c]));
            worst_naive = std::max(worst_naive, std::abs(gpu_naive[n][c] - expected[c]));
        }
    }
    EXPECT_LT(worst, 2e-6f);
    EXPECT_GT(worst_naive, 1e-3f);
    glDeleteTextures(1, &texture);
}

// pitfalls.md 7: a side over GL_MAX_3D_TEXTURE_SIZE is GL_INVALID_VALUE (and then a black image);
// upload_volume_texture resamples instead, keeping the box.
TEST_F(GlTest, OverTheSizeLimitIsAnErrorUnlessDownsampled) {
    const int limit = max_3d_texture_size();
    GLuint naive = 0;
    glGenTextures(1, &naive);
    glBindTexture(GL_TEXTURE_3D, naive);
    glTexStorage3D(GL_TEXTURE_3D, 1, GL_R32F, limit + 1, 2, 2);
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_VALUE));
    glDeleteTextures(1, &naive);

    Volume long_volume = make_volume("long", glm::ivec3(limit + 1, 2, 2), glm::dvec3(0.5, 1.0, 1.0), VoxelType::uint16);
    for (std::size_t n = 0; n < long_volume.voxel_count(); ++n) long_volume.voxels<std::uint16_t>()[n] = std::uint16_t(n % 997);
    long_volume.update_value_range();
    const VolumeTexture texture = upload_volume_texture(long_volume, TextureFormat::automatic);
    EXPECT_LE(texture.dims.x, limit);
    EXPECT_DOUBLE_EQ((texture.dims.x - 1) * texture.spacing_mm.x, limit * 0.5);   // same box
    glDeleteTextures(1, &texture.texture);
}

// The resampling itself: sphere:33 halved is sphere:17 exactly (both node-centred on the same box,
// so every second voxel of the one is a voxel of the other).
TEST(Downsample, HalvesTheIntervalsAndKeepsTheBox) {
    const Volume fine = make_builtin_volume("sphere:33");
    const Volume coarse = make_builtin_volume("sphere:17");
    const Volume halved = downsample_to_fit(fine, 32);
    ASSERT_EQ(halved.dims, coarse.dims);
    EXPECT_EQ(halved.spacing_mm, coarse.spacing_mm);
    for (std::size_t n = 0; n < coarse.voxel_count(); ++n)
        ASSERT_EQ(halved.voxels<float>()[n], coarse.voxels<float>()[n]) << "voxel " << n;
    const Volume twice = downsample_to_fit(fine, 16);   // 33 -> 17 -> 9
    EXPECT_EQ(twice.dims, glm::ivec3(9));
}

// A compile error names the shader file and its line as the file numbers it (the inserted
// #defines do not shift the numbers), and is a GlError.
TEST_F(GlTest, ShaderErrorNamesFileAndLine) {
    const std::string broken = "#version 330 core\nout vec4 result;\nvoid main() {\n    result = vec4(1.0) oops;\n}\n";
    try {
        build_program(kVertex, "probe.vert", broken, "broken.frag", {"RAY_MAX", "INTERP_LINEAR"});
        FAIL() << "the broken shader compiled";
    } catch (const GlError& e) {
        EXPECT_NE(std::string(e.what()).find("broken.frag:4:"), std::string::npos) << e.what();
    }
}

// ---- the surface the ray bounds draw (ray_bounds_pass.h) -------------------------------------------
// surface_faces lists each face between a sampled cell and one that is not, or the outside, once:
// checked on small grids by hand and on a random one against another count, per sampled cell
// 6 less its sampled neighbours.
MacroCells grid_of(glm::ivec3 dims) {
    MacroCells cells;
    cells.dims = dims;
    cells.value_min.assign(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z), 0.0f);
    cells.value_max = cells.value_min;
    return cells;
}

TEST(SurfaceFaces, AreTheFacesBetweenASampledCellAndOneThatIsNot) {
    const MacroCells cells = grid_of({3, 3, 3});
    std::vector<std::uint8_t> sampled(cells.count(), 0);
    EXPECT_TRUE(surface_faces(cells, sampled).empty());
    sampled[cells.index({1, 1, 1})] = 1;                      // one cell: its six faces
    std::vector<glm::ivec4> faces = surface_faces(cells, sampled);
    ASSERT_EQ(faces.size(), 6u);
    for (int face = 0; face < 6; ++face) EXPECT_EQ(faces[std::size_t(face)], glm::ivec4(1, 1, 1, face));
    sampled[cells.index({2, 1, 1})] = 1;                      // two along x: ten, none between them
    faces = surface_faces(cells, sampled);
    EXPECT_EQ(faces.size(), 10u);
    for (const glm::ivec4& f : faces) EXPECT_FALSE(f == glm::ivec4(1, 1, 1, 1) || f == glm::ivec4(2, 1, 1, 0));
    std::fill(sampled.begin(), sampled.end(), std::uint8_t(1));   // all: the grid's outside only
    faces = surface_faces(cells, sampled);
    EXPECT_EQ(faces.size(), 54u);

    const MacroCells random = grid_of({5, 4, 6});
    std::mt19937 generator(7);
    std::vector<std::uint8_t> some(random.count());
    for (auto& s : some) s = std::uint8_t(generator() % 2);
    std::size_t expected = 0;
    for (int z = 0; z < 6; ++z)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 5; ++x) {
                if (!some[random.index({x, y, z})]) continue;
                int sampled_neighbours = 0;
                for (const glm::ivec3 d : {glm::ivec3(1, 0, 0), glm::ivec3(0, 1, 0), glm::ivec3(0, 0, 1)})
                    for (const int side : {-1, 1}) {
                        const glm::ivec3 n = glm::ivec3(x, y, z) + side * d;
                        if (glm::all(glm::greaterThanEqual(n, glm::ivec3(0))) && glm::all(glm::lessThan(n, random.dims)))
                            sampled_neighbours += some[random.index(n)];
                    }
                expected += std::size_t(6 - sampled_neighbours);
            }
    faces = surface_faces(random, some);
    EXPECT_EQ(faces.size(), expected);
    for (const glm::ivec4& f : faces) {
        const glm::ivec3 c(f);
        EXPECT_TRUE(some[random.index(c)]);
        glm::ivec3 beyond = c;
        beyond[f.w / 2] += f.w % 2 ? 1 : -1;
        const bool outside = beyond[f.w / 2] < 0 || beyond[f.w / 2] >= random.dims[f.w / 2];
        EXPECT_TRUE(outside || !some[random.index(beyond)]) << c.x << " " << c.y << " " << c.z << " face " << f.w;
    }
}

// merge_coplanar_faces puts every face in exactly one rectangle, and a rectangle holds faces only:
// by hand (a full grid: one rectangle a side; two cells: the faces along their pair merge) and on
// the random grid above, each rectangle's faces counted against the list.
TEST(SurfaceFaces, MergeIntoRectanglesThatHoldEachFaceOnce) {
    const MacroCells cells = grid_of({3, 3, 3});
    std::vector<std::uint8_t> sampled(cells.count(), 1);
    std::vector<FaceRectangle> rectangles = merge_coplanar_faces(surface_faces(cells, sampled), cells.dims);
    ASSERT_EQ(rectangles.size(), 6u);
    for (const FaceRectangle& r : rectangles) EXPECT_EQ(r.cells_uv, glm::ivec2(3, 3)) << "face " << r.face;
    std::fill(sampled.begin(), sampled.end(), std::uint8_t(0));
    sampled[cells.index({1, 1, 1})] = sampled[cells.index({2, 1, 1})] = 1;   // two along x
    rectangles = merge_coplanar_faces(surface_faces(cells, sampled), cells.dims);
    EXPECT_EQ(rectangles.size(), 6u);   // the two x ends, and a 2 x 1 on each of the other four sides
    for (const FaceRectangle& r : rectangles)
        EXPECT_EQ(r.cells_uv, r.face / 2 == 0 ? glm::ivec2(1, 1) : r.face / 2 == 1 ? glm::ivec2(1, 2) : glm::ivec2(2, 1))
            << "face " << r.face;

    const MacroCells random = grid_of({5, 4, 6});
    std::mt19937 generator(7);
    std::vector<std::uint8_t> some(random.count());
    for (auto& s : some) s = std::uint8_t(generator() % 2);
    const std::vector<glm::ivec4> faces = surface_faces(random, some);
    rectangles = merge_coplanar_faces(faces, random.dims);
    EXPECT_LT(rectangles.size(), faces.size());
    std::map<std::array<int, 4>, int> times_covered;
    for (const glm::ivec4& f : faces) times_covered[{f.x, f.y, f.z, f.w}] = 0;
    for (const FaceRectangle& r : rectangles) {
        const int axis = r.face / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int dv = 0; dv < r.cells_uv.y; ++dv)
            for (int du = 0; du < r.cells_uv.x; ++du) {
                glm::ivec3 c = r.first_cell;
                c[u] += du;
                c[v] += dv;
                const auto face = times_covered.find({c.x, c.y, c.z, r.face});
                ASSERT_NE(face, times_covered.end()) << "no face at " << c.x << " " << c.y << " " << c.z << " side " << r.face;
                ++face->second;
            }
    }
    for (const auto& [face, times] : times_covered)
        EXPECT_EQ(times, 1) << face[0] << " " << face[1] << " " << face[2] << " side " << face[3];
}

}  // namespace
