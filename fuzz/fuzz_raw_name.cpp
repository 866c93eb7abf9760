// Fuzz target: raw files named NAME_WxHxD_TYPE.raw (docs/hardening.md).
//
// The input's first line is the file's name without ".raw" ('/' and NUL become '_', at most 200
// bytes); the rest is the file's content.
#include <algorithm>
#include <cstdio>
#include <string>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::uint8_t* end = data + size;
    const std::uint8_t* newline = std::find(data, end, std::uint8_t('\n'));
    std::string stem(data, newline);
    if (stem.size() > 200) stem.resize(200);
    std::replace(stem.begin(), stem.end(), '/', '_');
    std::replace(stem.begin(), stem.end(), '\0', '_');
    const std::uint8_t* content = newline == end ? end : newline + 1;
    const std::string path = write_scratch_file(stem + ".raw", content, std::size_t(end - content));
    read_volume_or_refuse(path);
    std::remove(path.c_str());   // a fresh name each time would fill the folder
    return 0;
}
