// What every fuzz target shares (docs/hardening.md): a per-process scratch folder, writing the
// fuzz input into a file there, and reading it as a volume with a small size limit.
//
// Expected outcomes of a bad input are the errors the readers promise: VolumeFileError,
// TransferFunctionError, std::invalid_argument.  Anything else (another exception, a crash, a
// sanitizer report, a leak, a hang) is a bug, and libFuzzer reports it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "volume_file.h"

// The fuzzers' limit on voxel data: 64 MiB, so a header that claims more is refused and the
// fuzzer never runs out of memory.
constexpr std::uint64_t kFuzzMaxVolumeBytes = std::uint64_t(64) << 20;

// A fresh folder for this process (under /dev/shm if it exists, else the temp folder), removed
// when the process exits normally.
const std::string& scratch_dir();

// Writes `size` bytes to scratch_dir()/name and returns the path.
std::string write_scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size);

// Reads `path` with kFuzzMaxVolumeBytes; a VolumeFileError is fine, a volume that reads must be
// self-consistent (bytes match dims x type, finite positive spacing, finite value range), else
// the process aborts.
void read_volume_or_refuse(const std::string& path);
