// The grey window of a maximum intensity projection (docs/02_sampling.md, "The grey window"):
// the data value shown black and the one shown white.  Chapter 02's rule: the CT (int16,
// Hounsfield units) gets the benchmark's 0..2000 HU, any other volume its own value range;
// --window LO,HI overrides it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "volume.h"

struct GreyWindow {
    float lo = 0.0f;   // shown black, data units
    float hi = 1.0f;   // shown white

    float grey(float value) const { return std::clamp((value - lo) / (hi - lo), 0.0f, 1.0f); }
};

// `option` is "" (the rule above) or "LO,HI", finite, with LO < HI; throws std::invalid_argument,
// naming `option_name`, otherwise (0,inf would show every value black).  Chapter 07 calls the
// option --grey, since its --window opens a window.
inline GreyWindow resolve_grey_window(const std::string& option, const Volume& volume,
                                      const std::string& option_name = "--window") {
    if (option.empty()) {
        if (volume.type == VoxelType::int16) return {0.0f, 2000.0f};
        return {volume.value_min, std::max(volume.value_max, volume.value_min + 1e-6f)};
    }
    GreyWindow window;
    char rest = 0;
    if (std::sscanf(option.c_str(), "%f,%f%c", &window.lo, &window.hi, &rest) != 2 || !std::isfinite(window.lo) ||
        !std::isfinite(window.hi) || !(window.lo < window.hi))
        throw std::invalid_argument(option_name + " '" + option + "': expected LO,HI, two finite numbers with LO < HI");
    return window;
}
