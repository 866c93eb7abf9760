// Reading and writing volume files (docs/01_rays_and_boxes.md, "Loading a volume").
//
// A NRRD file is a short text header, a blank line, then the voxels; a detached .nhdr header
// instead names a data file.  We read the header line by line, check every field we use, work
// out the data size, compare it with the limit and only then allocate and read.  Every problem
// becomes a VolumeFileError "PATH: problem" on one line.
#include "volume_file.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <new>
#include <sstream>

namespace fs = std::filesystem;

namespace {

// ---- small helpers ------------------------------------------------------------------------------

// Throws "path: problem".  Control characters (a '\r' in a bad header, say) become '?', so the
// message always stays on one line.
[[noreturn]] void fail(const std::string& path, const std::string& problem) {
    std::string message = path + ": " + problem;
    for (char& c : message)
        if (std::iscntrl(static_cast<unsigned char>(c))) c = '?';
    throw VolumeFileError(message);
}

// Quotes text from a file for a message, shortened so a binary blob cannot flood the terminal.
std::string in_quotes(const std::string& text) {
    return "'" + (text.size() > 60 ? text.substr(0, 60) + "..." : text) + "'";
}

std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string::npos) return "";
    return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string lowercase(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::vector<std::string> split_words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    return words;
}

// Strict unsigned integer: digits only (no sign, no spaces, no junk after), no overflow.
bool parse_uint(const std::string& s, std::uint64_t& value) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
    return error == std::errc() && end == s.data() + s.size();
}

// Strict finite number.  from_chars ignores the locale, unlike strtod.
bool parse_finite(const std::string& s, double& value) {
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
    return !s.empty() && error == std::errc() && end == s.data() + s.size() && std::isfinite(value);
}

// A count, like one of the sizes: a positive integer no larger than `max`.
std::uint64_t parse_count(const std::string& path, const std::string& field, const std::string& s,
                          std::uint64_t max) {
    std::uint64_t value = 0;
    if (!parse_uint(s, value) || value == 0)
        fail(path, field + ": " + in_quotes(s) + " is not a positive integer");
    if (value > max)
        fail(path, field + ": " + in_quotes(s) + " is too large (at most " + std::to_string(max) + ")");
    return value;
}

bool native_is_little_endian() {
    const std::uint16_t one = 1;
    unsigned char first = 0;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

// Reverses the bytes of every `width`-byte voxel.
void swap_bytes(std::vector<unsigned char>& bytes, std::size_t width) {
    if (width < 2) return;
    for (std::size_t i = 0; i + width <= bytes.size(); i += width)
        std::reverse(bytes.begin() + std::ptrdiff_t(i), bytes.begin() + std::ptrdiff_t(i + width));
}

// "256 x 256 x 108 x 2 bytes", for messages.
std::string shape_text(glm::ivec3 dims, VoxelType type) {
    return std::to_string(dims.x) + " x " + std::to_string(dims.y) + " x " + std::to_string(dims.z) +
           " x " + std::to_string(voxel_type_bytes(type)) + " bytes";
}

// The bytes the voxels need; refused if the product overflows or exceeds the limit.  This runs
// before anything is allocated, so a header that claims 10^15 voxels costs nothing.
std::uint64_t checked_data_bytes(const std::string& path, glm::ivec3 dims, VoxelType type,
                                 const VolumeLimits& limits) {
    const std::uint64_t factors[4] = {std::uint64_t(dims.x), std::uint64_t(dims.y),
                                      std::uint64_t(dims.z), voxel_type_bytes(type)};
    std::uint64_t total = 1;
    for (std::uint64_t f : factors) {
        if (total > std::numeric_limits<std::uint64_t>::max() / f)
            fail(path, "sizes " + shape_text(dims, type) + " overflows 64 bits");
        total *= f;
    }
    if (total > limits.max_bytes || total > std::numeric_limits<std::size_t>::max())
        fail(path, "sizes " + shape_text(dims, type) + " = " + std::to_string(total) +
                       " exceeds the limit of " + std::to_string(limits.max_bytes) +
                       " bytes (set VR_MAX_VOLUME_BYTES to raise it)");
    return total;
}

void allocate(const std::string& path, Volume& volume, std::uint64_t bytes) {
    try {
        volume.bytes.assign(std::size_t(bytes), 0);
    } catch (const std::bad_alloc&) {
        fail(path, "out of memory allocating " + std::to_string(bytes) + " bytes");
    }
}

std::ifstream open_binary(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) fail(path, "file not found");
    if (fs::is_directory(path, ec)) fail(path, "is a folder, not a volume file");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
    return in;
}

// ---- reading the voxel data ---------------------------------------------------------------------

// Raw data: exactly `bytes` bytes must remain from the stream's position to its end.  Checked
// before allocating too, so a short file that claims a large volume allocates nothing.
void check_raw_length(const std::string& path, std::istream& in, std::uint64_t bytes) {
    const std::streamoff start = in.tellg();
    in.seekg(0, std::ios::end);
    const std::streamoff end = in.tellg();
    in.seekg(start);
    const std::uint64_t available = end > start ? std::uint64_t(end - start) : 0;
    const std::string counts =
        ": " + std::to_string(available) + " bytes, expected " + std::to_string(bytes);
    if (available < bytes) fail(path, "data shorter than sizes x type" + counts);
    if (available > bytes) fail(path, "data longer than sizes x type" + counts);
}

void read_raw_data(const std::string& path, std::istream& in, std::vector<unsigned char>& out) {
    check_raw_length(path, in, out.size());
    if (!in.read(reinterpret_cast<char*>(out.data()), std::streamsize(out.size())))
        fail(path, "read error after " + std::to_string(in.gcount()) + " bytes");
}

// Frees zlib's state on every way out of read_gzip_data, errors included.
struct Inflater {
    z_stream z{};
    ~Inflater() { inflateEnd(&z); }
};

// Gzip data, decompressed straight into `out`, never writing more than out.size() bytes.
// Once `out` is full we offer zlib one spare byte: if it fills it, the data is too long.
void read_gzip_data(const std::string& path, std::istream& in, std::vector<unsigned char>& out) {
    Inflater inflater;
    z_stream& z = inflater.z;
    if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) fail(path, "cannot start zlib");  // 16: gzip
    std::vector<char> chunk(1 << 16);
    std::size_t done = 0;
    unsigned char spare = 0;
    for (int status = Z_OK; status != Z_STREAM_END;) {
        // Step 1: refill the input once zlib has used it all.
        if (z.avail_in == 0) {
            in.read(chunk.data(), std::streamsize(chunk.size()));
            if (in.gcount() == 0) fail(path, "gzip data is truncated");
            z.next_in = reinterpret_cast<Bytef*>(chunk.data());
            z.avail_in = uInt(in.gcount());
        }
        // Step 2: decompress into the rest of the volume (at most 1 GiB a call: avail_out is
        // 32 bits), or into the spare byte once the volume is full.
        const bool full = done == out.size();
        z.next_out = full ? &spare : out.data() + done;
        z.avail_out = full ? 1u : uInt(std::min<std::size_t>(out.size() - done, std::size_t(1) << 30));
        const uInt before = z.avail_out;
        status = inflate(&z, Z_NO_FLUSH);
        if (full && z.avail_out != before)
            fail(path, "data longer than sizes x type (expected " + std::to_string(out.size()) + " bytes)");
        if (!full) done += before - z.avail_out;
        // Step 3: Z_BUF_ERROR with no input left just means "give me more input".
        if (status == Z_BUF_ERROR && z.avail_in == 0) continue;
        if (status != Z_OK && status != Z_STREAM_END)
            fail(path, std::string("corrupt gzip data (") + (z.msg ? z.msg : "zlib error") + ")");
    }
    if (done < out.size())
        fail(path, "data shorter than sizes x type: " + std::to_string(done) + " bytes, expected " +
                       std::to_string(out.size()));
    if (z.avail_in > 0 || in.peek() != std::char_traits<char>::eof())
        fail(path, "data longer than sizes x type (bytes after the end of the gzip stream)");
}

// ---- the NRRD header ----------------------------------------------------------------------------

constexpr std::size_t kMaxHeaderLine = 1 << 16;

struct HeaderLine {
    std::string text;
    bool ended_by_newline = false;
    bool has_nul = false;
    bool too_long = false;
};

// Reads one line of at most kMaxHeaderLine bytes; a '\r' before the '\n' is dropped.
HeaderLine read_header_line(std::istream& in) {
    HeaderLine line;
    for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
        if (c == '\n') { line.ended_by_newline = true; break; }
        if (c == '\0') line.has_nul = true;
        if (line.text.size() == kMaxHeaderLine) { line.too_long = true; break; }
        line.text.push_back(char(c));
    }
    if (!line.text.empty() && line.text.back() == '\r') line.text.pop_back();
    return line;
}

// The header's fields by name, lowercase with spaces removed ("data file" and "datafile" are one
// field), so fields.at("spacedirections") is `space directions:`.
using Fields = std::map<std::string, std::string>;

// Reads the magic line and the fields, and stops after the blank line, at the first data byte.
Fields read_nrrd_header(const std::string& path, std::istream& in) {
    // Step 1: the magic, NRRD0001 .. NRRD0005.
    const std::string magic = read_header_line(in).text;
    if (magic.size() != 8 || magic.compare(0, 7, "NRRD000") != 0 || magic[7] < '1' || magic[7] > '5')
        fail(path, "not a NRRD file (first line " + in_quotes(magic.substr(0, 16)) +
                       ", expected NRRD0001 to NRRD0005)");
    // Step 2: one field a line, up to the blank line.
    Fields fields;
    for (int number = 2;; ++number) {
        const HeaderLine line = read_header_line(in);
        const std::string where = "header line " + std::to_string(number);
        if (line.has_nul) fail(path, "NUL byte in " + where);
        if (line.too_long) fail(path, where + " is longer than " + std::to_string(kMaxHeaderLine) + " bytes");
        if (!line.ended_by_newline && line.text.empty()) {              // end of file
            if (fields.count("datafile")) return fields;                // fine for a detached header
            fail(path, "header never ends (no blank line)");
        }
        const std::string text = trim(line.text);
        if (text.empty()) return fields;                                // the blank line
        if (text[0] == '#') continue;                                   // a comment
        const auto colon = text.find(':');
        if (colon == std::string::npos) fail(path, where + ": " + in_quotes(text) + " is not 'field: value'");
        if (colon + 1 < text.size() && text[colon + 1] == '=') continue;  // "key:=value": not ours
        std::string name = lowercase(text.substr(0, colon));
        name.erase(std::remove(name.begin(), name.end(), ' '), name.end());
        if (fields.count(name))
            fail(path, where + ": field " + in_quotes(text.substr(0, colon)) + " given twice");
        fields[name] = trim(text.substr(colon + 1));  // unknown fields are kept, and ignored
    }
}

const std::string& required(const std::string& path, const Fields& fields, const std::string& name) {
    const auto it = fields.find(name);
    if (it == fields.end()) fail(path, "missing field '" + name + "'");
    return it->second;
}

// NRRD's names for the types we support (the "type" field of the NRRD format), and float32.
VoxelType parse_type(const std::string& path, const std::string& text) {
    std::string name;  // lowercase, one space between words: "unsigned  Short" -> "unsigned short"
    for (const std::string& word : split_words(lowercase(text))) name += (name.empty() ? "" : " ") + word;
    static const std::map<std::string, VoxelType> names = {
        {"uchar", VoxelType::uint8}, {"unsigned char", VoxelType::uint8}, {"uint8", VoxelType::uint8},
        {"uint8_t", VoxelType::uint8}, {"signed char", VoxelType::int8}, {"int8", VoxelType::int8},
        {"int8_t", VoxelType::int8}, {"short", VoxelType::int16}, {"short int", VoxelType::int16},
        {"signed short", VoxelType::int16}, {"signed short int", VoxelType::int16},
        {"int16", VoxelType::int16}, {"int16_t", VoxelType::int16}, {"ushort", VoxelType::uint16},
        {"unsigned short", VoxelType::uint16}, {"unsigned short int", VoxelType::uint16},
        {"uint16", VoxelType::uint16}, {"uint16_t", VoxelType::uint16}, {"float", VoxelType::float32},
        {"float32", VoxelType::float32}};
    const auto it = names.find(name);
    if (it == names.end())
        fail(path, "type " + in_quotes(text) +
                       " is not supported (supported: uint8, int8, uint16, int16, float)");
    return it->second;
}

// The words of a field that must have exactly three.
std::vector<std::string> three_words(const std::string& path, const std::string& field,
                                     const std::string& text) {
    std::vector<std::string> words = split_words(text);
    if (words.size() != 3) fail(path, field + ": expected 3 values, got " + std::to_string(words.size()));
    return words;
}

// The box runs from the first voxel centre to the last (volume.h): one voxel along an axis
// would make it flat, and a flat box leaves the camera nothing to frame (docs/hardening.md).
void check_at_least_two(const std::string& path, glm::ivec3 dims) {
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 2)
            fail(path, "sizes: " + std::to_string(dims[a]) + " voxel along axis " +
                           std::to_string(a + 1) + "; at least 2 are needed (the box runs between "
                           "the first and last voxel centres)");
}

glm::ivec3 parse_sizes(const std::string& path, const std::string& text) {
    const std::vector<std::string> words = three_words(path, "sizes", text);
    glm::ivec3 dims;
    for (int a = 0; a < 3; ++a)
        dims[a] = int(parse_count(path, "sizes", words[a], std::numeric_limits<int>::max()));
    check_at_least_two(path, dims);
    return dims;
}

// Spacings the renderer's float geometry can hold: below 1e-6 mm the box collapses to 0 in
// float, above 1e6 mm its corners overflow (docs/hardening.md).
constexpr double kMinSpacingMm = 1e-6, kMaxSpacingMm = 1e6;

void check_spacing_range(const std::string& path, glm::dvec3 spacing) {
    for (int a = 0; a < 3; ++a)
        if (spacing[a] < kMinSpacingMm || spacing[a] > kMaxSpacingMm) {
            char text[160];
            std::snprintf(text, sizeof text, "spacing %g mm along axis %d is outside [%g, %g] mm",
                          spacing[a], a + 1, kMinSpacingMm, kMaxSpacingMm);
            fail(path, text);
        }
}

glm::dvec3 parse_spacings(const std::string& path, const std::string& text) {
    const std::vector<std::string> words = three_words(path, "spacings", text);
    glm::dvec3 spacing;
    for (int a = 0; a < 3; ++a)
        if (!parse_finite(words[a], spacing[a]) || spacing[a] <= 0.0)
            fail(path, "spacings: " + in_quotes(words[a]) + " is not a finite positive number");
    return spacing;
}

// "(0.95,0,0) (0,0.95,0) (0,0,1.5)": axis a must point along +a, and its length is the spacing.
// Rotated or flipped volumes are refused rather than rendered wrongly.
glm::dvec3 parse_space_directions(const std::string& path, const std::string& text) {
    std::string s = text;  // without blanks: "(0.95,0,0)(0,0.95,0)(0,0,1.5)"
    s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == ' ' || c == '\t'; }), s.end());
    const std::string field = "space directions: ";
    glm::dvec3 spacing;
    std::size_t pos = 0;
    for (int a = 0; a < 3; ++a) {
        // Step 1: the next "(x,y,z)", split at the commas.
        const std::size_t close = s.find(')', pos);
        if (pos >= s.size() || s[pos] != '(' || close == std::string::npos)
            fail(path, field + in_quotes(text) + " is not 3 vectors like (0.9,0,0) (0,0.9,0) (0,0,1.5)");
        std::vector<std::string> parts;
        std::istringstream inner(s.substr(pos + 1, close - pos - 1));
        for (std::string part; std::getline(inner, part, ',');) parts.push_back(part);
        pos = close + 1;
        // Step 2: three numbers, all zero except number a, which must be positive.
        const std::string axis = "axis " + std::to_string(a + 1);
        if (parts.size() != 3) fail(path, field + axis + " does not have 3 components");
        for (int c = 0; c < 3; ++c) {
            double v = 0.0;
            if (!parse_finite(parts[c], v))
                fail(path, field + in_quotes(parts[c]) + " is not a finite number");
            if (c == a) spacing[a] = v;
            else if (v != 0.0)
                fail(path, field + axis + " is not axis-aligned (rotated volumes are not supported)");
        }
        if (spacing[a] < 0.0) fail(path, field + axis + " points backwards (flipped axes are not supported)");
        if (spacing[a] == 0.0) fail(path, field + axis + " has length 0");
    }
    if (pos != s.size()) fail(path, field + in_quotes(text) + " has more than 3 vectors");
    return spacing;
}

// Every axis must be spatial: no colour or vector axes.
void check_kinds(const std::string& path, const std::string& text) {
    for (const std::string& w : three_words(path, "kinds", text))
        if (w != "domain" && w != "space" && w != "none" && w != "???")
            fail(path, "kinds: " + in_quotes(w) + " is not a spatial axis (expected domain or space)");
}

// Everything the header says, checked; no voxel read yet.
struct NrrdInfo {
    glm::ivec3 dims{0};
    glm::dvec3 spacing{1.0};
    VoxelType type = VoxelType::uint8;
    bool gzip = false;
    bool big_endian = false;
    bool data_at_end = false;         // "byte skip: -1": the data is the last bytes of the file
    std::uint64_t byte_skip = 0;
};

NrrdInfo interpret_header(const std::string& path, const Fields& f) {
    NrrdInfo info;
    // Step 1: dimension, type and sizes.
    const std::string& dimension = required(path, f, "dimension");
    if (dimension != "3")
        fail(path, "dimension " + std::to_string(parse_count(path, "dimension", dimension, 1000)) +
                       " is not supported: this tutorial renders 3D volumes");
    info.type = parse_type(path, required(path, f, "type"));
    info.dims = parse_sizes(path, required(path, f, "sizes"));
    // Step 2: the spacing, from `spacings` or axis-aligned `space directions` (default 1 mm).
    // `space origin` is ignored: every volume starts at 0 (volume.h).
    if (f.count("spacings") && f.count("spacedirections"))
        fail(path, "both 'spacings' and 'space directions' given");
    if (f.count("spacings")) info.spacing = parse_spacings(path, f.at("spacings"));
    if (f.count("spacedirections")) info.spacing = parse_space_directions(path, f.at("spacedirections"));
    check_spacing_range(path, info.spacing);
    if (f.count("kinds")) check_kinds(path, f.at("kinds"));
    // Step 3: how the bytes are stored.  Without `endian`, little-endian.
    const std::string encoding = lowercase(required(path, f, "encoding"));
    info.gzip = encoding == "gzip" || encoding == "gz";
    if (!info.gzip && encoding != "raw")
        fail(path, "encoding " + in_quotes(encoding) + " is not supported (supported: raw, gzip)");
    const std::string endian = f.count("endian") ? lowercase(f.at("endian")) : "little";
    if (endian != "little" && endian != "big")
        fail(path, "endian: " + in_quotes(endian) + " is not little or big");
    info.big_endian = endian == "big";
    // Step 4: what to skip before the data: `byte skip` 0, N or -1 (raw only); no `line skip`.
    if (f.count("lineskip") && f.at("lineskip") != "0")
        fail(path, "line skip " + in_quotes(f.at("lineskip")) + " is not supported (only 0)");
    const std::string skip = f.count("byteskip") ? f.at("byteskip") : "0";
    info.data_at_end = skip == "-1";
    if (!info.data_at_end && !parse_uint(skip, info.byte_skip))
        fail(path, "byte skip: " + in_quotes(skip) + " is not -1 or a non-negative integer");
    if (info.gzip && skip != "0") fail(path, "byte skip " + skip + " is not supported with gzip encoding");
    return info;
}

Volume read_nrrd(const std::string& path, std::ifstream& in, const VolumeLimits& limits) {
    // Step 1: the header and what it means; the data size is checked before allocating.
    const Fields fields = read_nrrd_header(path, in);
    const NrrdInfo info = interpret_header(path, fields);
    const std::uint64_t bytes = checked_data_bytes(path, info.dims, info.type, limits);
    // Step 2: where the data is: in this file after the blank line, or in the data file, named
    // relative to the header's folder.
    std::ifstream detached;
    std::istream* data = &in;
    std::string where = path;  // what data errors start with
    if (fields.count("datafile")) {
        const std::string& name = fields.at("datafile");
        if (name.empty() || name == "LIST" || split_words(name).size() != 1)
            fail(path, "data file: " + in_quotes(name) + " is not supported (one data file only)");
        const std::string data_path = (fs::path(path).parent_path() / name).string();
        std::error_code ec;
        if (!fs::is_regular_file(data_path, ec)) fail(path, "data file '" + data_path + "' not found");
        detached.open(data_path, std::ios::binary);
        if (!detached) fail(path, "cannot open data file '" + data_path + "': " + std::strerror(errno));
        data = &detached;
        where = path + ": data file " + data_path;
    }
    // Step 3: skip to the data.
    if (info.data_at_end) {
        data->seekg(0, std::ios::end);
        if (std::uint64_t(data->tellg()) < bytes)
            fail(where, "data shorter than sizes x type (byte skip -1)");
        data->seekg(-std::streamoff(bytes), std::ios::end);
    } else {
        data->seekg(std::streamoff(info.byte_skip), std::ios::cur);
    }
    // Step 4: allocate and read, then bring multi-byte voxels to this machine's byte order.
    Volume volume;
    volume.dims = info.dims;
    volume.spacing_mm = info.spacing;
    volume.type = info.type;
    if (!info.gzip) check_raw_length(where, *data, bytes);
    allocate(path, volume, bytes);
    if (info.gzip) read_gzip_data(where, *data, volume.bytes);
    else read_raw_data(where, *data, volume.bytes);
    if (info.big_endian == native_is_little_endian()) swap_bytes(volume.bytes, voxel_type_bytes(info.type));
    return volume;
}

// ---- raw files named NAME_WxHxD_TYPE.raw --------------------------------------------------------

Volume read_raw_by_name(const std::string& path, std::ifstream& in, const VolumeLimits& limits) {
    // Step 1: split "fuel_64x64x64_uint8" at its last two underscores (NAME may have more).
    const std::string stem = fs::path(path).stem().string();
    const std::string expected = "the name does not match NAME_WxHxD_TYPE.raw (e.g. fuel_64x64x64_uint8.raw)";
    const auto type_at = stem.rfind('_');
    if (type_at == std::string::npos || type_at == 0) fail(path, expected);
    const auto dims_at = stem.rfind('_', type_at - 1);
    if (dims_at == std::string::npos) fail(path, expected);
    const std::string type_name = stem.substr(type_at + 1);
    static const std::map<std::string, VoxelType> types = {
        {"uint8", VoxelType::uint8}, {"int8", VoxelType::int8}, {"uint16", VoxelType::uint16},
        {"int16", VoxelType::int16}, {"float32", VoxelType::float32}};
    if (!types.count(type_name)) fail(path, expected + "; unknown TYPE " + in_quotes(type_name));
    // Step 2: "64x64x64": exactly two x's between three strict positive integers.
    std::string dims_text = stem.substr(dims_at + 1, type_at - dims_at - 1);
    if (std::count(dims_text.begin(), dims_text.end(), 'x') != 2 ||
        dims_text.find_first_not_of("0123456789x") != std::string::npos)
        fail(path, expected);
    std::replace(dims_text.begin(), dims_text.end(), 'x', ' ');
    const std::vector<std::string> words = split_words(dims_text);
    std::uint64_t d[3] = {0, 0, 0};
    for (int a = 0; a < 3; ++a)
        if (words.size() != 3 || !parse_uint(words[a], d[a]) || d[a] == 0 ||
            d[a] > std::uint64_t(std::numeric_limits<int>::max()))
            fail(path, expected);
    // Step 3: the file must hold exactly that many bytes, little-endian, 1 mm apart.
    Volume volume;
    volume.dims = glm::ivec3(int(d[0]), int(d[1]), int(d[2]));
    check_at_least_two(path, volume.dims);
    volume.type = types.at(type_name);
    volume.spacing_mm = glm::dvec3(1.0);
    const std::uint64_t bytes = checked_data_bytes(path, volume.dims, volume.type, limits);
    std::error_code ec;
    const std::uint64_t file_bytes = fs::file_size(path, ec);
    if (file_bytes != bytes)
        fail(path, "file is " + std::to_string(file_bytes) + " bytes but the name says " +
                       shape_text(volume.dims, volume.type) + " = " + std::to_string(bytes));
    allocate(path, volume, bytes);
    read_raw_data(path, in, volume.bytes);
    if (!native_is_little_endian()) swap_bytes(volume.bytes, voxel_type_bytes(volume.type));
    return volume;
}

// ---- after reading ------------------------------------------------------------------------------

// NaN becomes the smallest finite value, +inf the largest, -inf the smallest (volume.h).
void replace_non_finite(const std::string& path, Volume& volume) {
    float* v = volume.voxels<float>();
    const std::size_t n = volume.voxel_count();
    // Step 1: count the non-finite voxels and find the range of the others.
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    std::size_t nans = 0, infinities = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (std::isnan(v[i])) ++nans;
        else if (std::isinf(v[i])) ++infinities;
        else {
            lo = std::min(lo, v[i]);
            hi = std::max(hi, v[i]);
        }
    }
    if (nans + infinities == 0) return;
    if (nans + infinities == n) fail(path, "all " + std::to_string(n) + " voxels are NaN or infinite");
    // Step 2: replace them, and say so once.
    for (std::size_t i = 0; i < n; ++i) {
        if (std::isnan(v[i])) v[i] = lo;
        else if (std::isinf(v[i])) v[i] = v[i] > 0 ? hi : lo;
    }
    std::fprintf(stderr, "%s: %zu NaN and %zu infinite voxels replaced (see common/volume.h)\n", path.c_str(),
                 nans, infinities);
}

}  // namespace

VolumeLimits VolumeLimits::from_environment() {
    VolumeLimits limits;
    const char* text = std::getenv("VR_MAX_VOLUME_BYTES");
    if (text == nullptr || *text == '\0') return limits;
    if (!parse_uint(text, limits.max_bytes) || limits.max_bytes == 0)
        throw VolumeFileError("VR_MAX_VOLUME_BYTES: " + in_quotes(text) +
                              " is not a positive integer (bytes)");
    return limits;
}

Volume read_volume_file(const std::string& path, const VolumeLimits& limits) {
    std::ifstream in = open_binary(path);
    if (in.peek() == std::char_traits<char>::eof()) fail(path, "empty file");
    const bool raw = lowercase(fs::path(path).extension().string()) == ".raw";
    Volume volume = raw ? read_raw_by_name(path, in, limits) : read_nrrd(path, in, limits);
    if (volume.type == VoxelType::float32) replace_non_finite(path, volume);
    volume.update_value_range();
    volume.name = path;
    return volume;
}

void write_nrrd(const Volume& volume, const std::string& path) {
    const std::size_t width = voxel_type_bytes(volume.type);
    if (volume.bytes.size() != volume.voxel_count() * width)
        fail(path, "cannot write: the volume has " + std::to_string(volume.bytes.size()) +
                       " bytes, its dims and type say " + std::to_string(volume.voxel_count() * width));
    // Step 1: the header; %.17g writes every double so that it reads back exactly.
    char spacings[128];
    std::snprintf(spacings, sizeof spacings, "%.17g %.17g %.17g", volume.spacing_mm.x, volume.spacing_mm.y,
                  volume.spacing_mm.z);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, std::string("cannot create: ") + std::strerror(errno));
    out << "NRRD0004\n# written by common/volume_file.cpp\n"
        << "type: " << (volume.type == VoxelType::float32 ? "float" : voxel_type_name(volume.type)) << "\n"
        << "dimension: 3\nsizes: " << volume.dims.x << ' ' << volume.dims.y << ' ' << volume.dims.z << "\n"
        << "spacings: " << spacings << "\nkinds: domain domain domain\nendian: little\nencoding: raw\n\n";
    // Step 2: the voxels, little-endian; a big-endian machine writes a swapped copy.
    std::vector<unsigned char> swapped;
    if (!native_is_little_endian()) swap_bytes(swapped = volume.bytes, width);
    const std::vector<unsigned char>& bytes = native_is_little_endian() ? volume.bytes : swapped;
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) fail(path, "write failed (disk full?)");
}
