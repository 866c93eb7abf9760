// Reading volumes from files: NRRD (attached .nrrd, detached .nhdr + data file; raw or gzip)
// and raw files named NAME_WxHxD_TYPE.raw (docs/01_rays_and_boxes.md, "Loading a volume").
//
// Every malformed file is refused with a VolumeFileError whose message is one line naming the
// file and the problem, before anything large is allocated.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "volume.h"

struct VolumeFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct VolumeLimits {
    // Largest voxel data a file may claim, in bytes; the environment variable
    // VR_MAX_VOLUME_BYTES overrides it.  2 GiB holds a 1024^3 16-bit volume.
    std::uint64_t max_bytes = std::uint64_t(2) << 30;
    static VolumeLimits from_environment();
};

// Reads a .nrrd, .nhdr or NAME_WxHxD_TYPE.raw file.
Volume read_volume_file(const std::string& path, const VolumeLimits& limits = VolumeLimits::from_environment());

// Writes a volume as an attached NRRD (raw encoding, native little-endian); used by tests.
void write_nrrd(const Volume& volume, const std::string& path);
