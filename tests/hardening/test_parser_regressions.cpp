// Regression tests for what fuzzing found in the parsers (docs/hardening.md, "Fuzzing"): each
// test is one input a fuzz target reported, reduced, with the behaviour the fix guarantees.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "transfer_function.h"
#include "volume_file.h"

namespace fs = std::filesystem;

namespace {

bool in_unit_range(float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; }

// A folder of this process's own in the temp folder; each test file is removed after use, and
// the folder with it.
fs::path temp_dir() {
    return fs::temp_directory_path() / ("vr_test_parser_regressions_" + std::to_string(getpid()));
}

std::string write_temp(const std::string& name, const std::string& bytes) {
    fs::create_directories(temp_dir());
    const fs::path path = temp_dir() / name;
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return path.string();
}

// Reads the file `name` holding `bytes`: success if it is refused with a message containing
// `expected` ("" : success if it reads).
::testing::AssertionResult refused_with(const std::string& name, const std::string& bytes,
                                        const std::string& expected) {
    const std::string path = write_temp(name, bytes);
    std::string message;
    try {
        read_volume_file(path, VolumeLimits{});
    } catch (const VolumeFileError& e) {
        message = e.what();
    }
    fs::remove(path);
    fs::remove(temp_dir());   // empty again
    if (expected.empty() ? message.empty() : message.find(expected) != std::string::npos)
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << name << ": got '" << message << "', expected '" << expected << "'";
}

std::string nrrd(const std::string& sizes, const std::string& spacings, std::size_t voxels) {
    return "NRRD0004\ntype: uint8\ndimension: 3\nsizes: " + sizes + "\nspacings: " + spacings +
           "\nencoding: raw\n\n" + std::string(voxels, '\x07');
}

}  // namespace

// fuzz_transfer_function: points spanning more than FLT_MAX (-3e38 .. 3e38).  The span
// b.value - a.value overflowed to infinity in float, so opacity_at between the points was
// inf / inf = NaN.
TEST(ParserRegressions, TransferFunctionSpanWiderThanFloatMaxInterpolates) {
    const TransferFunction tf = parse_transfer_function(
        "opacity -3e38 0\nopacity 3e38 1\ncolour -3e38 0 0 0\ncolour 3e38 1 1 1\n", "wide.tf");
    // The naive float formula gives NaN here; that is what the fix replaces.
    const float a = -3e38f, b = 3e38f, v = std::nextafter(b, 0.0f);
    EXPECT_TRUE(std::isnan((v - a) / (b - a)));
    EXPECT_TRUE(in_unit_range(tf.opacity_at(v)));
    EXPECT_NEAR(tf.opacity_at(v), 1.0f, 1e-6f);
    EXPECT_NEAR(tf.opacity_at(0.0f), 0.5f, 1e-6f);
    EXPECT_NEAR(tf.colour_at(1.5e38f).g, 0.75f, 1e-6f);
}

// fuzz_transfer_function: a table over [-3e38, 3e38] (a float volume may span that).  In float,
// value_hi - value_lo is infinite, so entry 0's value was lo + inf * 0 = NaN, and interpolating
// at NaN read one point past the end of the vector (AddressSanitizer: heap-buffer-overflow).
TEST(ParserRegressions, TransferTableOverARangeWiderThanFloatMaxIsFinite) {
    const TransferFunction tf = parse_transfer_function(
        "opacity -3e38 0\nopacity 3e38 1\ncolour -3e38 0 0 0\ncolour 3e38 1 1 1\n", "wide.tf");
    const float lo = -3e38f, hi = 3e38f;
    EXPECT_TRUE(std::isinf(hi - lo));   // why the naive float arithmetic broke
    const TransferTable table(tf, 0.5f, lo, hi, 64);
    for (const glm::vec4& entry : table.rgba)
        for (int c = 0; c < 4; ++c) EXPECT_TRUE(in_unit_range(entry[c])) << c;
    for (const float v : {lo, hi, 0.0f}) {
        const glm::vec4 rgba = table.lookup(v);
        for (int c = 0; c < 4; ++c) EXPECT_TRUE(in_unit_range(rgba[c])) << v;
    }
    EXPECT_EQ(table.lookup(lo), table.rgba.front());
    EXPECT_EQ(table.lookup(hi), table.rgba.back());
}

// A NaN value (never in a volume: common/volume.h replaces NaN voxels) must still not read
// outside the points: it gets the first point's value.
TEST(ParserRegressions, TransferFunctionAtNaNStaysInsideThePoints) {
    const TransferFunction tf = parse_transfer_function(
        "opacity 0 0.25\nopacity 10 1\ncolour 0 1 0 0\ncolour 10 0 0 1\n", "nan.tf");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(tf.opacity_at(nan), 0.25f);
    EXPECT_EQ(tf.colour_at(nan), glm::vec3(1.0f, 0.0f, 0.0f));
}

// fuzz_transfer_function: a table over an empty range [3e38, 3e38] (a constant float volume).
// The range was widened to [lo, lo + 1], but lo + 1 == lo in float above 2^24, so the index
// scale was 63 / 0 = inf and lookup(lo) computed int(0 * inf) = int(NaN) (UBSan:
// float-cast-overflow).  Now the range is widened by at least one float step.
TEST(ParserRegressions, TransferTableOverAnEmptyRangeOfHugeValuesIsFinite) {
    const TransferFunction tf =
        parse_transfer_function("opacity 3e38 1\ncolour 3e38 1 1 1\n", "flat.tf");
    for (const float value : {3e38f, 3e7f, std::numeric_limits<float>::max(), 0.0f}) {
        EXPECT_EQ(value + 1.0f > value, value < 1e7f) << "the naive widening fails above 2^24";
        const TransferTable table(tf, 0.5f, value, value, 64);
        EXPECT_GT(table.value_hi, table.value_lo) << value;
        const glm::vec4 rgba = table.lookup(value);
        for (int c = 0; c < 4; ++c) EXPECT_TRUE(in_unit_range(rgba[c])) << value;
    }
}

// End to end (tests/hardening/bad_input.sh): ch02 and ch03 crashed (SIGSEGV) on a 1 x 1 x 1 volume
// and on spacings of 1e-300 mm: the box, from the first voxel centre to the last, is a point
// (in float, for 1e-300), and the orbit camera framing a point has no direction.  The reader now
// refuses such files with a one-line error.
TEST(ParserRegressions, VolumeWithOneVoxelAlongAnAxisIsRefused) {
    EXPECT_TRUE(refused_with("one.nrrd", nrrd("1 1 1", "1 1 1", 1),
                             "one.nrrd: sizes: 1 voxel along axis 1; at least 2 are needed"));
    EXPECT_TRUE(refused_with("flat.nrrd", nrrd("2 2 1", "1 1 1", 4), "1 voxel along axis 3"));
    EXPECT_TRUE(refused_with("v_4x1x4_uint8.raw", std::string(16, '\x07'), "1 voxel along axis 2"));
    EXPECT_TRUE(refused_with("two.nrrd", nrrd("2 2 2", "1 1 1", 8), ""));   // the smallest box reads
}

TEST(ParserRegressions, SpacingsTheFloatGeometryCannotHoldAreRefused) {
    EXPECT_EQ(float(1e-300), 0.0f);   // why: in float the box's corner is 0 (or, above FLT_MAX, inf)
    EXPECT_TRUE(refused_with("tiny.nrrd", nrrd("2 2 2", "1 1e-300 1", 8),
                             "tiny.nrrd: spacing 1e-300 mm along axis 2 is outside [1e-06, 1e+06] mm"));
    EXPECT_TRUE(refused_with("huge.nrrd", nrrd("2 2 2", "1e300 1 1", 8), "along axis 1 is outside"));
    const std::string directions = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n"
                                   "space directions: (1,0,0) (0,1,0) (0,0,1e-9)\nencoding: raw\n\n" +
                                   std::string(8, '\x07');
    EXPECT_TRUE(refused_with("dirs.nrrd", directions, "along axis 3 is outside"));
    EXPECT_TRUE(refused_with("ends.nrrd", nrrd("2 2 2", "1e-6 1e6 0.5", 8), ""));   // the limits read
}
