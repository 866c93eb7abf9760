// Fuzz target: the gzip path of the NRRD reader (docs/hardening.md).
//
// Every input reaches the decompressor: the first 4 bytes choose a valid header (sizes 2..16 a
// side, one of the 5 types); byte 4 chooses how the rest becomes the data:
//   bit 0 clear: the rest is the gzip data as it is (corrupt streams, truncation, junk);
//   bit 0 set:   the rest is compressed here first, so valid streams of every length reach the
//                length checks; bit 1 set then appends the rest's first byte as trailing junk,
//                bit 2 set drops the stream's last byte (truncation inside the trailer).
#include <zlib.h>

#include <string>
#include <vector>

#include "fuzz_support.h"

namespace {

std::vector<std::uint8_t> gzip(const std::uint8_t* data, std::size_t size) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
    std::vector<std::uint8_t> out(deflateBound(&z, uLong(size)) + 64);
    z.next_in = const_cast<Bytef*>(data);
    z.avail_in = uInt(size);
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 5) return -1;   // not kept in the corpus
    static const char* const kTypes[5] = {"uint8", "int8", "uint16", "int16", "float"};
    const std::string header = "NRRD0005\ntype: " + std::string(kTypes[data[3] % 5]) +
                               "\ndimension: 3\nsizes: " + std::to_string(2 + data[0] % 15) + " " +
                               std::to_string(2 + data[1] % 15) + " " + std::to_string(2 + data[2] % 15) +
                               "\nspacings: 1 1 1\nencoding: gzip\n\n";
    const std::uint8_t mode = data[4];
    const std::uint8_t* rest = data + 5;
    const std::size_t rest_size = size - 5;
    std::vector<std::uint8_t> file(header.begin(), header.end());
    if (mode & 1) {
        std::vector<std::uint8_t> stream = gzip(rest, rest_size);
        if ((mode & 4) && !stream.empty()) stream.pop_back();
        file.insert(file.end(), stream.begin(), stream.end());
        if ((mode & 2) && rest_size > 0) file.push_back(rest[0]);
    } else {
        file.insert(file.end(), rest, rest + rest_size);
    }
    read_volume_or_refuse(write_scratch_file("input.nrrd", file.data(), file.size()));
    return 0;
}
