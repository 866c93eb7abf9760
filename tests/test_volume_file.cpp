// Unit tests of common/volume_file.cpp: every malformed file is refused with a one-line
// VolumeFileError naming the file and the problem; good files read back exactly.
//
// Test files are written into a fresh folder under the system temp folder, one per test
// process, removed at the end.
#include "volume_file.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// ---- helpers ------------------------------------------------------------------------------------

const fs::path& temp_dir() {
    static const fs::path dir = [] {
        const fs::path d = fs::temp_directory_path() / ("vr_test_volume_file_" + std::to_string(getpid()));
        fs::remove_all(d);
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

struct RemoveTempDir : ::testing::Environment {
    void TearDown() override { fs::remove_all(temp_dir()); }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveTempDir);

std::string write_file(const std::string& name, const std::string& bytes) {
    const fs::path path = temp_dir() / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return path.string();
}

std::string n_bytes(std::size_t n, char c = '\x07') { return std::string(n, c); }

// A valid 2 x 2 x 2 uint8 header's fields; tests change one line to make it bad.
const std::string kFields = "type: uint8\ndimension: 3\nsizes: 2 2 2\nspacings: 1 1 1\nencoding: raw\n";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// An attached NRRD: magic, fields, blank line, data.
std::string nrrd(const std::string& fields, const std::string& data = n_bytes(8)) {
    return "NRRD0004\n" + fields + "\n" + data;
}

// Gzip-compresses bytes (deflate with a gzip wrapper: window bits 16 + MAX_WBITS).
std::string gzip(const std::string& data) {
    z_stream z{};
    EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
    std::string out(deflateBound(&z, uLong(data.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = uInt(data.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

// Expects read_volume_file to throw a VolumeFileError of one line, starting "path: ", that
// contains `phrase`.
void expect_error(const std::string& path, const std::string& phrase,
                  const VolumeLimits& limits = VolumeLimits{}) {
    try {
        read_volume_file(path, limits);
        ADD_FAILURE() << path << " was read; expected an error containing \"" << phrase << "\"";
    } catch (const VolumeFileError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << "does not start with the path: " << message;
        EXPECT_NE(message.find(phrase), std::string::npos) << "\"" << phrase << "\" not in: " << message;
    }
}

// Writes an attached NRRD with these fields and data, then expects the error.
void expect_nrrd_error(const std::string& name, const std::string& fields, const std::string& phrase,
                       const std::string& data = n_bytes(8)) {
    expect_error(write_file(name, nrrd(fields, data)), phrase);
}

// ---- bad files: each is refused with a clear message ----------------------------------------

TEST(VolumeFileErrors, MissingFile) {
    expect_error((temp_dir() / "nothing_here.nrrd").string(), "file not found");
}

TEST(VolumeFileErrors, EmptyFile) { expect_error(write_file("empty.nrrd", ""), "empty file"); }

TEST(VolumeFileErrors, WrongMagic) {
    expect_error(write_file("magic.nrrd", "P6\n2 2\n255\n" + n_bytes(12)), "not a NRRD file");
    expect_error(write_file("magic9.nrrd", "NRRD0009\n" + kFields + "\n" + n_bytes(8)), "not a NRRD file");
    expect_error(write_file("magic_binary.nrrd", std::string("\0\1\2\3", 4) + n_bytes(100)),
                 "not a NRRD file");
}

TEST(VolumeFileErrors, UnsupportedType) {
    expect_nrrd_error("int32.nrrd", replaced(kFields, "uint8", "int32"), "type 'int32' is not supported");
    expect_nrrd_error("double.nrrd", replaced(kFields, "uint8", "double"), "type 'double' is not supported");
    expect_nrrd_error("block.nrrd", replaced(kFields, "uint8", "block"), "type 'block' is not supported");
}

TEST(VolumeFileErrors, MissingType) {
    expect_nrrd_error("no_type.nrrd", replaced(kFields, "type: uint8\n", ""), "missing field 'type'");
}

TEST(VolumeFileErrors, UnsupportedEncoding) {
    expect_nrrd_error("bzip2.nrrd", replaced(kFields, "raw", "bzip2"), "encoding 'bzip2' is not supported");
    expect_nrrd_error("ascii.nrrd", replaced(kFields, "raw", "ascii"), "encoding 'ascii' is not supported");
}

TEST(VolumeFileErrors, MissingEncoding) {
    expect_nrrd_error("no_encoding.nrrd", replaced(kFields, "encoding: raw\n", ""),
                      "missing field 'encoding'");
}

TEST(VolumeFileErrors, Dimension2) {
    expect_nrrd_error("dim2.nrrd",
                      replaced(replaced(kFields, "dimension: 3", "dimension: 2"), "2 2 2", "2 4"),
                      "dimension 2 is not supported: this tutorial renders 3D volumes");
}

TEST(VolumeFileErrors, Dimension4) {
    expect_nrrd_error("dim4.nrrd",
                      replaced(replaced(kFields, "dimension: 3", "dimension: 4"), "2 2 2", "2 2 2 1"),
                      "dimension 4 is not supported: this tutorial renders 3D volumes");
}

TEST(VolumeFileErrors, SizesMissing) {
    expect_nrrd_error("no_sizes.nrrd", replaced(kFields, "sizes: 2 2 2\n", ""), "missing field 'sizes'");
}

TEST(VolumeFileErrors, SizesZero) {
    expect_nrrd_error("sizes0.nrrd", replaced(kFields, "2 2 2", "2 0 2"),
                      "sizes: '0' is not a positive integer");
}

TEST(VolumeFileErrors, SizesNegative) {
    expect_nrrd_error("sizes_neg.nrrd", replaced(kFields, "2 2 2", "2 2 -2"),
                      "sizes: '-2' is not a positive integer");
}

TEST(VolumeFileErrors, SizesNonNumeric) {
    expect_nrrd_error("sizes_abc.nrrd", replaced(kFields, "2 2 2", "2 two 2"),
                      "sizes: 'two' is not a positive integer");
    expect_nrrd_error("sizes_junk.nrrd", replaced(kFields, "2 2 2", "2 2 2mm"),
                      "sizes: '2mm' is not a positive integer");
    expect_nrrd_error("sizes_plus.nrrd", replaced(kFields, "2 2 2", "+2 2 2"),
                      "sizes: '+2' is not a positive integer");
    expect_nrrd_error("sizes_float.nrrd", replaced(kFields, "2 2 2", "2 2.0 2"),
                      "sizes: '2.0' is not a positive integer");
}

TEST(VolumeFileErrors, SizesTooFew) {
    expect_nrrd_error("sizes_few.nrrd", replaced(kFields, "2 2 2", "2 2"), "sizes: expected 3 values, got 2");
}

TEST(VolumeFileErrors, SizesTooMany) {
    expect_nrrd_error("sizes_many.nrrd", replaced(kFields, "2 2 2", "2 2 2 2"),
                      "sizes: expected 3 values, got 4");
}

TEST(VolumeFileErrors, SizesTooLargeForAnInteger) {
    expect_nrrd_error("sizes_huge.nrrd", replaced(kFields, "2 2 2", "2 99999999999999999999999 2"),
                      "sizes: '99999999999999999999999' is not a positive integer");
    expect_nrrd_error("sizes_int.nrrd", replaced(kFields, "2 2 2", "2 3000000000 2"), "is too large");
}

TEST(VolumeFileErrors, SizesProductOverflows64Bits) {
    expect_nrrd_error(
        "overflow.nrrd",
        replaced(replaced(kFields, "2 2 2", "2000000000 2000000000 2000000000"), "uint8", "float"),
        "overflows 64 bits");
}

TEST(VolumeFileErrors, ExceedsTheMemoryLimit) {
    const std::string path =
        write_file("limit.nrrd", nrrd(replaced(kFields, "2 2 2", "8 8 8"), n_bytes(512)));
    expect_error(path, "sizes 8 x 8 x 8 x 1 bytes = 512 exceeds the limit of 100 bytes", VolumeLimits{100});
    EXPECT_NO_THROW(read_volume_file(path, VolumeLimits{512}));
    // The default limit, with a header that claims far more than any machine has.
    expect_nrrd_error("limit_default.nrrd",
                      replaced(replaced(kFields, "2 2 2", "100000 100000 100000"), "uint8", "short"),
                      "sizes 100000 x 100000 x 100000 x 2 bytes = 2000000000000000 exceeds the limit of "
                      "2147483648 bytes (set VR_MAX_VOLUME_BYTES to raise it)");
}

TEST(VolumeFileErrors, DataShorter) {
    expect_nrrd_error("short_data.nrrd", kFields, "data shorter than sizes x type: 7 bytes, expected 8",
                      n_bytes(7));
    expect_nrrd_error("no_data.nrrd", kFields, "data shorter than sizes x type: 0 bytes, expected 8", "");
}

TEST(VolumeFileErrors, DataLonger) {
    expect_nrrd_error("long_data.nrrd", kFields, "data longer than sizes x type: 9 bytes, expected 8",
                      n_bytes(9));
    expect_nrrd_error("newline_data.nrrd", kFields, "data longer than sizes x type", n_bytes(8) + "\n");
}

TEST(VolumeFileErrors, CorruptGzip) {
    // A valid gzip member header (magic, deflate, no flags, time, xfl, os), then garbage.
    const std::string garbage =
        std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", 10) + n_bytes(40, '\xff');
    expect_nrrd_error("corrupt.nrrd", replaced(kFields, "raw", "gzip"), "corrupt gzip data", garbage);
    expect_nrrd_error("not_gzip.nrrd", replaced(kFields, "raw", "gzip"), "corrupt gzip data", n_bytes(8));
}

TEST(VolumeFileErrors, TruncatedGzip) {
    const std::string whole = gzip(n_bytes(4096, 'a') + n_bytes(4096, 'b'));
    const std::string fields = replaced(replaced(kFields, "2 2 2", "16 16 32"), "raw", "gz");
    EXPECT_NO_THROW(read_volume_file(write_file("whole.nrrd", nrrd(fields, whole)), VolumeLimits{}));
    expect_nrrd_error("truncated.nrrd", fields, "gzip data is truncated", whole.substr(0, whole.size() / 2));
    expect_nrrd_error("no_trailer.nrrd", fields, "gzip data is truncated", whole.substr(0, whole.size() - 4));
}

TEST(VolumeFileErrors, GzipDataShorterOrLonger) {
    const std::string fields = replaced(kFields, "raw", "gzip");
    expect_nrrd_error("gz_short.nrrd", fields, "data shorter than sizes x type: 7 bytes, expected 8",
                      gzip(n_bytes(7)));
    expect_nrrd_error("gz_long.nrrd", fields, "data longer than sizes x type", gzip(n_bytes(9)));
    expect_nrrd_error("gz_trailing.nrrd", fields, "data longer than sizes x type", gzip(n_bytes(8)) + "x");
}

TEST(VolumeFileErrors, DetachedDataFileMissing) {
    const std::string path =
        write_file("detached/missing.nhdr", "NRRD0004\n" + kFields + "data file: gone.raw\n");
    const std::string data_path = (temp_dir() / "detached" / "gone.raw").string();
    expect_error(path, "data file '" + data_path + "' not found");
}

TEST(VolumeFileErrors, DetachedDataShorter) {
    write_file("detached/short.raw", n_bytes(5));
    const std::string path =
        write_file("detached/short.nhdr", "NRRD0004\n" + kFields + "datafile: short.raw\n");
    expect_error(path, "short.raw: data shorter than sizes x type: 5 bytes, expected 8");
}

TEST(VolumeFileErrors, SpacingZero) {
    expect_nrrd_error("spacing0.nrrd", replaced(kFields, "spacings: 1 1 1", "spacings: 1 0 1"),
                      "spacings: '0' is not a finite positive number");
}

TEST(VolumeFileErrors, SpacingNegative) {
    expect_nrrd_error("spacing_neg.nrrd", replaced(kFields, "spacings: 1 1 1", "spacings: 1 1 -1.5"),
                      "spacings: '-1.5' is not a finite positive number");
}

TEST(VolumeFileErrors, SpacingInfiniteOrNaN) {
    expect_nrrd_error("spacing_inf.nrrd", replaced(kFields, "spacings: 1 1 1", "spacings: inf 1 1"),
                      "spacings: 'inf' is not a finite positive number");
    expect_nrrd_error("spacing_big.nrrd", replaced(kFields, "spacings: 1 1 1", "spacings: 1e999 1 1"),
                      "spacings: '1e999' is not a finite positive number");
    expect_nrrd_error("spacing_nan.nrrd", replaced(kFields, "spacings: 1 1 1", "spacings: 1 nan 1"),
                      "spacings: 'nan' is not a finite positive number");
    expect_nrrd_error("spacing_few.nrrd", replaced(kFields, "spacings: 1 1 1", "spacings: 1 1"),
                      "spacings: expected 3 values, got 2");
}

TEST(VolumeFileErrors, SpaceDirectionsRotatedOrFlipped) {
    const std::string fields = replaced(kFields, "spacings: 1 1 1\n", "");
    expect_nrrd_error("rotated.nrrd", fields + "space directions: (0.7,0.7,0) (0,1,0) (0,0,1)\n",
                      "not axis-aligned");
    expect_nrrd_error("permuted.nrrd", fields + "space directions: (0,1,0) (1,0,0) (0,0,1)\n",
                      "not axis-aligned");
    expect_nrrd_error("flipped.nrrd", fields + "space directions: (1,0,0) (0,-1,0) (0,0,1)\n",
                      "flipped axes are not supported");
    expect_nrrd_error("none_axis.nrrd", fields + "space directions: none (0,1,0) (0,0,1)\n",
                      "is not 3 vectors");
    expect_nrrd_error("two_axes.nrrd", fields + "space directions: (1,0,0) (0,1,0)\n", "is not 3 vectors");
    expect_nrrd_error("both.nrrd", kFields + "space directions: (1,0,0) (0,1,0) (0,0,1)\n",
                      "both 'spacings'");
}

TEST(VolumeFileErrors, BadKinds) {
    expect_nrrd_error("kinds_rgb.nrrd", kFields + "kinds: RGB-color domain domain\n",
                      "kinds: 'RGB-color' is not a spatial axis");
    expect_nrrd_error("kinds_two.nrrd", kFields + "kinds: domain domain\n",
                      "kinds: expected 3 values, got 2");
}

TEST(VolumeFileErrors, BadEndian) {
    expect_nrrd_error("endian.nrrd", kFields + "endian: middle\n", "endian: 'middle' is not little or big");
}

TEST(VolumeFileErrors, HeaderLineWithoutColon) {
    // Line 1 is the magic, line 2 `type`, line 3 `dimension`.
    expect_nrrd_error("no_colon.nrrd", replaced(kFields, "dimension: 3\n", "dimension: 3\nno colon here\n"),
                      "header line 4: 'no colon here' is not 'field: value'");
}

TEST(VolumeFileErrors, NulByteInHeader) {
    expect_nrrd_error("nul.nrrd", replaced(kFields, "dimension: 3", std::string("dimension: 3\0", 13)),
                      "NUL byte in header line 3");
}

TEST(VolumeFileErrors, HeaderNeverEnds) {
    expect_error(write_file("no_blank.nrrd", "NRRD0004\n" + kFields), "header never ends (no blank line)");
    expect_error(write_file("no_newline.nrrd", "NRRD0004\n" + kFields + "content: x"),
                 "header never ends (no blank line)");
}

TEST(VolumeFileErrors, FieldGivenTwice) {
    expect_nrrd_error("twice.nrrd", kFields + "type: int16\n", "header line 7: field 'type' given twice");
}

TEST(VolumeFileErrors, UnsupportedSkips) {
    expect_nrrd_error("line_skip.nrrd", kFields + "line skip: 2\n", "line skip '2' is not supported");
    expect_nrrd_error("gz_skip.nrrd", replaced(kFields, "raw", "gzip") + "byte skip: -1\n",
                      "not supported with gzip");
    expect_nrrd_error("bad_skip.nrrd", kFields + "byte skip: -2\n", "byte skip: '-2' is not -1");
}

TEST(VolumeFileErrors, AllVoxelsNonFinite) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<float> v(8, nan);
    expect_nrrd_error("all_nan.nrrd", replaced(kFields, "uint8", "float") + "endian: little\n",
                      "all 8 voxels are NaN or infinite",
                      std::string(reinterpret_cast<const char*>(v.data()), 32));
}

TEST(VolumeFileErrors, RawNameDoesNotParse) {
    const std::string pattern = "does not match NAME_WxHxD_TYPE.raw";
    expect_error(write_file("volume.raw", n_bytes(8)), pattern);
    expect_error(write_file("fuel_2x2_uint8.raw", n_bytes(4)), pattern);
    expect_error(write_file("fuel_2x2x2x2_uint8.raw", n_bytes(16)), pattern);
    expect_error(write_file("fuel_2x0x2_uint8.raw", n_bytes(8)), pattern);
    expect_error(write_file("fuel_2xx2_uint8.raw", n_bytes(8)), pattern);
    expect_error(write_file("fuel_2x 2x2_uint8.raw", n_bytes(8)), pattern);
    expect_error(write_file("fuel_2x-2x2_uint8.raw", n_bytes(8)), pattern);
    expect_error(write_file("fuel_2x2x2_int32.raw", n_bytes(32)), "unknown TYPE 'int32'");
}

TEST(VolumeFileErrors, RawSizeDisagreesWithName) {
    expect_error(write_file("fuel_4x4x4_uint16.raw", n_bytes(100)),
                 "file is 100 bytes but the name says 4 x 4 x 4 x 2 bytes = 128");
}

TEST(VolumeFileErrors, MessageStaysOnOneLine) {
    // A carriage return inside a value must not split the message.
    expect_nrrd_error("cr.nrrd", replaced(kFields, "uint8", "uint8\rX"), "is not supported");
}

TEST(VolumeFileErrors, BadEnvironmentLimit) {
    ASSERT_EQ(setenv("VR_MAX_VOLUME_BYTES", "12kB", 1), 0);
    try {
        VolumeLimits::from_environment();
        ADD_FAILURE() << "VR_MAX_VOLUME_BYTES=12kB was accepted";
    } catch (const VolumeFileError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("VR_MAX_VOLUME_BYTES: '12kB' is not a positive integer", 0), 0u)
            << e.what();
    }
    ASSERT_EQ(setenv("VR_MAX_VOLUME_BYTES", "0", 1), 0);
    EXPECT_THROW(VolumeLimits::from_environment(), VolumeFileError);
    unsetenv("VR_MAX_VOLUME_BYTES");
}

TEST(VolumeFileErrors, WriteToMissingFolder) {
    const Volume v = make_volume("v", glm::ivec3(2), glm::dvec3(1.0), VoxelType::uint8);
    EXPECT_THROW(write_nrrd(v, (temp_dir() / "no_such_folder" / "v.nrrd").string()), VolumeFileError);
}

// ---- good files ---------------------------------------------------------------------------------

// Writes a volume with varied bytes (negative and large values included), reads it back.
void expect_round_trip(VoxelType type) {
    Volume v = make_volume("v", glm::ivec3(5, 3, 2), glm::dvec3(0.1, 1.0 / 3.0, 2.5e-3), type);
    for (std::size_t i = 0; i < v.bytes.size(); ++i) v.bytes[i] = static_cast<unsigned char>(i * 37 + 11);
    if (type == VoxelType::float32)  // keep the floats finite: bytes make up numbers of any size
        for (std::size_t i = 0; i < v.voxel_count(); ++i) v.voxels<float>()[i] = float(i) * -1.25f + 3.0f;
    v.update_value_range();
    const std::string path =
        (temp_dir() / (std::string("round_trip_") + voxel_type_name(type) + ".nrrd")).string();
    write_nrrd(v, path);
    const Volume r = read_volume_file(path, VolumeLimits{});
    EXPECT_EQ(r.name, path);
    EXPECT_EQ(r.type, type);
    EXPECT_EQ(r.dims, v.dims);
    EXPECT_EQ(r.spacing_mm, v.spacing_mm);  // %.17g: exact
    EXPECT_EQ(r.bytes, v.bytes);
    EXPECT_EQ(r.value_min, v.value_min);
    EXPECT_EQ(r.value_max, v.value_max);
}

TEST(VolumeFileRead, RoundTripUint8) { expect_round_trip(VoxelType::uint8); }
TEST(VolumeFileRead, RoundTripInt8) { expect_round_trip(VoxelType::int8); }
TEST(VolumeFileRead, RoundTripUint16) { expect_round_trip(VoxelType::uint16); }
TEST(VolumeFileRead, RoundTripInt16) { expect_round_trip(VoxelType::int16); }
TEST(VolumeFileRead, RoundTripFloat32) { expect_round_trip(VoxelType::float32); }

TEST(VolumeFileRead, BigEndianInt16) {
    // -2 = 0xfffe, 258 = 0x0102, big-endian: most significant byte first.
    const std::string data = std::string("\xff\xfe\x01\x02", 4) + n_bytes(12, '\0');
    const std::string fields = replaced(kFields, "uint8", "int16") + "endian: big\n";
    const Volume v = read_volume_file(write_file("big.nrrd", nrrd(fields, data)), VolumeLimits{});
    EXPECT_EQ(v.type, VoxelType::int16);
    EXPECT_EQ(v.voxels<std::int16_t>()[0], -2);
    EXPECT_EQ(v.voxels<std::int16_t>()[1], 258);
    EXPECT_EQ(v.value_min, -2.0f);
    EXPECT_EQ(v.value_max, 258.0f);
}

TEST(VolumeFileRead, TypeAliases) {
    const std::vector<std::pair<std::string, VoxelType>> aliases = {
        {"uchar", VoxelType::uint8}, {"unsigned char", VoxelType::uint8}, {"uint8_t", VoxelType::uint8},
        {"signed char", VoxelType::int8}, {"int8", VoxelType::int8}, {"int8_t", VoxelType::int8},
        {"short", VoxelType::int16}, {"short int", VoxelType::int16}, {"signed short", VoxelType::int16},
        {"signed short int", VoxelType::int16}, {"int16_t", VoxelType::int16}, {"int16", VoxelType::int16},
        {"ushort", VoxelType::uint16}, {"unsigned short", VoxelType::uint16},
        {"unsigned short int", VoxelType::uint16}, {"uint16", VoxelType::uint16},
        {"uint16_t", VoxelType::uint16}, {"float", VoxelType::float32}};
    for (const auto& [alias, type] : aliases) {
        SCOPED_TRACE(alias);
        const std::string data = n_bytes(8 * voxel_type_bytes(type), '\0');
        const std::string path = write_file("alias.nrrd", nrrd(replaced(kFields, "uint8", alias), data));
        EXPECT_EQ(read_volume_file(path, VolumeLimits{}).type, type);
    }
}

TEST(VolumeFileRead, GzipAttached) {
    std::string data;
    for (int i = 0; i < 4 * 5 * 6; ++i) data.push_back(char(i));
    const std::string fields = replaced(replaced(kFields, "2 2 2", "4 5 6"), "raw", "gzip");
    const Volume v = read_volume_file(write_file("gz.nrrd", nrrd(fields, gzip(data))), VolumeLimits{});
    EXPECT_EQ(v.dims, glm::ivec3(4, 5, 6));
    EXPECT_EQ(std::string(v.bytes.begin(), v.bytes.end()), data);
    EXPECT_EQ(v.value_max, 119.0f);
}

TEST(VolumeFileRead, GzipDetached) {
    const std::vector<std::int16_t> values = {-1024, 0, 1, 2, 3, 4, 5, 3071};
    const std::string data(reinterpret_cast<const char*>(values.data()), 16);
    write_file("gzdir/voxels.raw.gz", gzip(data));
    const std::string fields =
        replaced(replaced(kFields, "uint8", "int16"), "raw", "gzip") + "endian: little\n";
    const std::string path =
        write_file("gzdir/gz.nhdr", "NRRD0005\n" + fields + "data file: voxels.raw.gz\n");
    const Volume v = read_volume_file(path, VolumeLimits{});
    EXPECT_EQ(v.value_min, -1024.0f);
    EXPECT_EQ(v.value_max, 3071.0f);
    EXPECT_EQ(v.voxels<std::int16_t>()[7], 3071);
}

TEST(VolumeFileRead, DetachedRawWithByteSkip) {
    write_file("skip/data.bin", "some preamble" + n_bytes(8, '\x05'));
    const std::string fields = kFields + "datafile: data.bin\nbyte skip: -1\n";
    const Volume v = read_volume_file(write_file("skip/skip.nhdr", "NRRD0004\n" + fields), VolumeLimits{});
    EXPECT_EQ(v.value_min, 5.0f);
    write_file("skip/data13.bin", "13 bytes junk" + n_bytes(8, '\x06'));
    const std::string fields13 = kFields + "data file: data13.bin\nbyte skip: 13\n";
    EXPECT_EQ(
        read_volume_file(write_file("skip/skip13.nhdr", "NRRD0004\n" + fields13), VolumeLimits{}).value_max,
        6.0f);
}

TEST(VolumeFileRead, CommentsKeyValuesUnknownFieldsAndCrLf) {
    std::string header =
        "NRRD0004\r\n# a comment\r\nmy key:=my value\r\ncontent: test\r\n"
        "space: left-posterior-superior\r\nspace origin: (1,2,3)\r\nkinds: domain space none\r\n"
        "some future field: whatever\r\n";
    for (char c : kFields) header += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const Volume v = read_volume_file(write_file("crlf.nrrd", header + "\r\n" + n_bytes(8)), VolumeLimits{});
    EXPECT_EQ(v.dims, glm::ivec3(2));
    EXPECT_EQ(v.value_max, 7.0f);
}

TEST(VolumeFileRead, SpaceDirectionsAsSpacing) {
    const std::string fields =
        replaced(kFields, "spacings: 1 1 1\n", "space directions: (0.95,0,0) (0, 0.95, 0) (0,0,1.5)\n");
    const Volume v = read_volume_file(write_file("directions.nrrd", nrrd(fields)), VolumeLimits{});
    EXPECT_EQ(v.spacing_mm, glm::dvec3(0.95, 0.95, 1.5));
}

TEST(VolumeFileRead, NoSpacingMeansOneMillimetre) {
    const Volume v = read_volume_file(
        write_file("no_spacing.nrrd", nrrd(replaced(kFields, "spacings: 1 1 1\n", ""))), VolumeLimits{});
    EXPECT_EQ(v.spacing_mm, glm::dvec3(1.0));
}

TEST(VolumeFileRead, RawConvention) {
    std::vector<std::uint16_t> values(4 * 3 * 2);
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::uint16_t(1000 * i);
    const std::string path =
        write_file("my_fuel_4x3x2_uint16.raw",
                   std::string(reinterpret_cast<const char*>(values.data()), values.size() * 2));
    const Volume v = read_volume_file(path, VolumeLimits{});
    EXPECT_EQ(v.name, path);
    EXPECT_EQ(v.dims, glm::ivec3(4, 3, 2));
    EXPECT_EQ(v.type, VoxelType::uint16);
    EXPECT_EQ(v.spacing_mm, glm::dvec3(1.0));
    EXPECT_EQ(v.value(3, 2, 1), 23000.0f);
    EXPECT_EQ(read_volume_file(write_file("fuel_2x2x2_uint8.raw", n_bytes(8)), VolumeLimits{}).type,
              VoxelType::uint8);
}

TEST(VolumeFileRead, NaNAndInfinityReplaced) {
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> values = {1.0f, std::nanf(""), -2.0f,         inf,
                                       -inf, 5.0f,          std::nanf(""), std::nanf("")};
    const std::string path =
        write_file("nan.nrrd", nrrd(replaced(kFields, "uint8", "float"),
                                    std::string(reinterpret_cast<const char*>(values.data()), 32)));
    ::testing::internal::CaptureStderr();
    const Volume v = read_volume_file(path, VolumeLimits{});
    const std::string warning = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(warning, path + ": 3 NaN and 2 infinite voxels replaced (see common/volume.h)\n");
    const std::vector<float> expected = {1.0f, -2.0f, -2.0f, 5.0f, -2.0f, 5.0f, -2.0f, -2.0f};
    EXPECT_EQ(std::vector<float>(v.voxels<float>(), v.voxels<float>() + 8), expected);
    EXPECT_EQ(v.value_min, -2.0f);
    EXPECT_EQ(v.value_max, 5.0f);
}

TEST(VolumeFileRead, EnvironmentOverridesTheLimit) {
    unsetenv("VR_MAX_VOLUME_BYTES");
    EXPECT_EQ(VolumeLimits::from_environment().max_bytes, std::uint64_t(2) << 30);
    const std::string path = write_file("env.nrrd", nrrd(kFields));
    ASSERT_EQ(setenv("VR_MAX_VOLUME_BYTES", "7", 1), 0);
    EXPECT_EQ(VolumeLimits::from_environment().max_bytes, 7u);
    expect_error(path, "exceeds the limit of 7 bytes (set VR_MAX_VOLUME_BYTES",
                 VolumeLimits::from_environment());
    EXPECT_THROW(read_volume_file(path), VolumeFileError);  // the default argument reads it too
    ASSERT_EQ(setenv("VR_MAX_VOLUME_BYTES", "8", 1), 0);
    EXPECT_NO_THROW(read_volume_file(path));
    ASSERT_EQ(setenv("VR_MAX_VOLUME_BYTES", "9000000000", 1), 0);
    EXPECT_EQ(VolumeLimits::from_environment().max_bytes, 9000000000u);
    unsetenv("VR_MAX_VOLUME_BYTES");
}

// The real CT, when data/get_cranium.sh has fetched it.
TEST(VolumeFileRead, Cranium) {
    if (!fs::exists(VR_CRANIUM_PATH)) GTEST_SKIP() << VR_CRANIUM_PATH << " missing: run data/get_cranium.sh";
    const Volume v = read_volume_file(VR_CRANIUM_PATH, VolumeLimits{});
    EXPECT_EQ(v.dims, glm::ivec3(256, 256, 108));
    EXPECT_EQ(v.type, VoxelType::int16);
    EXPECT_EQ(v.spacing_mm, glm::dvec3(0.9570312, 0.9570312, 1.5));
    EXPECT_LE(v.value_min, -1000.0f);  // air
    EXPECT_GE(v.value_max, 1500.0f);   // bone
}

}  // namespace
