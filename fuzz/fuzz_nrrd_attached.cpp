// Fuzz target: an attached NRRD (.nrrd), the whole input is the file (docs/hardening.md).
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    read_volume_or_refuse(write_scratch_file("input.nrrd", data, size));
    return 0;
}
