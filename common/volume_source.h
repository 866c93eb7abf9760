// Where a chapter's --volume comes from: a file path, or a built-in spec such as "sphere:64".
#pragma once

#include <string>

#include "volume.h"

// Throws VolumeFileError (file) or std::invalid_argument (bad spec) with a one-line message.
Volume open_volume(const std::string& path_or_spec);

// The chapters' default volume: the CT if data/get_cranium.sh has made it, else shepp-logan:128.
std::string default_volume_spec();
