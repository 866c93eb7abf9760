// Fuzz target: a detached NRRD header (.nhdr) and its data file (docs/hardening.md).
//
// The input is HEADER, then the separator line "--data--\n", then DATA: HEADER becomes
// input.nhdr and DATA becomes data.raw beside it (no separator: all header, empty data file).
// The seeds' headers say "data file: data.raw"; the fuzzer may name any other file.
#include <algorithm>
#include <cstring>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const char kSeparator[] = "--data--\n";
    const std::size_t separator_size = std::strlen(kSeparator);
    const std::uint8_t* end = data + size;
    const std::uint8_t* at = std::search(data, end, kSeparator, kSeparator + separator_size);
    const std::size_t header_size = std::size_t(at - data);
    const std::uint8_t* payload = at == end ? end : at + separator_size;
    write_scratch_file("data.raw", payload, std::size_t(end - payload));
    read_volume_or_refuse(write_scratch_file("input.nhdr", data, header_size));
    return 0;
}
