// Fuzz target: the transfer-function text parser (common/transfer_function.h).
//
// A text that parses must give a transfer function the renderer can use: finite colour and
// opacity in [0, 1] everywhere, and a lookup table without NaN, over the CT's range and over
// the function's own range.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "transfer_function.h"

namespace {

void check(bool ok, const char* what) {
    if (ok) return;
    std::fprintf(stderr, "fuzz: transfer function parsed, but %s\n", what);
    std::abort();
}

bool unit(float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; }

void check_table(const TransferFunction& tf, float lo, float hi) {
    const TransferTable table(tf, 0.5f, lo, hi, 64);
    for (const glm::vec4& entry : table.rgba)
        for (int c = 0; c < 4; ++c) check(unit(entry[c]), "a table entry is not in [0, 1]");
    for (const float v : {lo, hi, 0.5f * lo + 0.5f * hi, lo - 1.0f, hi + 1.0f}) {
        const glm::vec4 rgba = table.lookup(v);
        for (int c = 0; c < 4; ++c) check(unit(rgba[c]), "a lookup is not in [0, 1]");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    TransferFunction tf;
    try {
        tf = parse_transfer_function(std::string(data, data + size), "fuzz.tf");
    } catch (const TransferFunctionError&) {
        return 0;   // refused: the expected outcome for a bad text
    }
    check(!tf.colour.empty() && !tf.opacity.empty(), "it has no points");
    check(std::isfinite(tf.unit_distance_mm) && tf.unit_distance_mm > 0.0f, "unit distance is not positive");
    for (const auto& p : tf.opacity) {
        check(unit(tf.opacity_at(p.value)), "opacity at a point is not in [0, 1]");
        check(unit(tf.opacity_at(std::nextafter(p.value, 0.0f))), "opacity near a point is not in [0, 1]");
    }
    for (const auto& p : tf.colour) {
        const glm::vec3 rgb = tf.colour_at(p.value);
        check(unit(rgb.r) && unit(rgb.g) && unit(rgb.b), "colour at a point is not in [0, 1]");
    }
    check_table(tf, -1024.0f, 3071.0f);
    check_table(tf, std::min(tf.opacity.front().value, tf.colour.front().value),
                std::max(tf.opacity.back().value, tf.colour.back().value));
    return 0;
}
