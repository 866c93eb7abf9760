#include "volume_source.h"

#include <cstdlib>
#include <filesystem>

#include "phantoms.h"
#include "volume_file.h"

Volume open_volume(const std::string& path_or_spec) {
    if (is_builtin_volume_spec(path_or_spec)) return make_builtin_volume(path_or_spec);
    return read_volume_file(path_or_spec);
}

std::string default_volume_spec() {
    // VR_CRANIUM overrides where the CT is; the build records where data/get_cranium.sh puts it.
    const char* from_environment = std::getenv("VR_CRANIUM");
    const std::string cranium = from_environment ? from_environment : VR_DEFAULT_CRANIUM;
    std::error_code error;
    if (std::filesystem::is_regular_file(cranium, error)) return cranium;
    return "shepp-logan:128";
}
