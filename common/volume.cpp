#include "volume.h"

#include <algorithm>
#include <limits>

const char* voxel_type_name(VoxelType type) {
    switch (type) {
    case VoxelType::uint8: return "uint8";
    case VoxelType::int8: return "int8";
    case VoxelType::uint16: return "uint16";
    case VoxelType::int16: return "int16";
    case VoxelType::float32: return "float32";
    }
    return "?";
}

std::size_t voxel_type_bytes(VoxelType type) {
    switch (type) {
    case VoxelType::uint8:
    case VoxelType::int8: return 1;
    case VoxelType::uint16:
    case VoxelType::int16: return 2;
    case VoxelType::float32: return 4;
    }
    return 0;
}

float Volume::value(int i, int j, int k) const {
    const std::size_t n = index(i, j, k);
    return visit_voxels(*this, [n](const auto* v) { return float(v[n]); });
}

void Volume::update_value_range() {
    visit_voxels(*this, [this](const auto* v) {
        float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
        const std::size_t n = voxel_count();
        for (std::size_t i = 0; i < n; ++i) {
            lo = std::min(lo, float(v[i]));
            hi = std::max(hi, float(v[i]));
        }
        value_min = n ? lo : 0.0f;
        value_max = n ? hi : 0.0f;
    });
}

Volume make_volume(std::string name, glm::ivec3 dims, glm::dvec3 spacing_mm, VoxelType type) {
    Volume volume;
    volume.name = std::move(name);
    volume.dims = dims;
    volume.spacing_mm = spacing_mm;
    volume.type = type;
    volume.bytes.assign(volume.voxel_count() * voxel_type_bytes(type), 0);
    return volume;
}
