#include "transfer_function.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace {

// Piecewise-linear interpolation over points sorted by value, constant beyond the ends.
// NaN gets the first point (it would otherwise find no upper point).  The fraction is worked out
// in double: two points 3e38 apart span more than a float holds (docs/hardening.md).
template <class Point, class Get>
auto interpolate(const std::vector<Point>& points, float value, Get get) {
    if (!(value > points.front().value)) return get(points.front());
    if (value >= points.back().value) return get(points.back());
    const auto upper = std::upper_bound(points.begin(), points.end(), value,
                                        [](float v, const Point& p) { return v < p.value; });
    const Point& b = *upper;
    const Point& a = *(upper - 1);
    const float f = b.value > a.value
                        ? float((double(value) - a.value) / (double(b.value) - a.value)) : 1.0f;
    return get(a) + f * (get(b) - get(a));
}

const char* kCtBone = R"(# ct-bone: the VTK benchmark scene's bone (../shared/tools/vtk_peer/README.md)
unit_distance_mm 1
opacity -1024 0
opacity   150 0
opacity  1500 0.8
opacity  3071 0.8
colour -1024 0    0    0
colour   150 0.55 0.25 0.15
colour   400 0.88 0.60 0.29
colour  1500 1    0.98 0.90
colour  3071 1    1    1
)";

const char* kGrey = R"(# grey: the benchmark's MIP window, black at <= 0 HU to white at 2000 HU, opaque
unit_distance_mm 1
opacity 0 1
colour    0 0 0 0
colour 2000 1 1 1
)";

}  // namespace

glm::vec3 TransferFunction::colour_at(float value) const {
    return interpolate(colour, value, [](const ColourPoint& p) { return p.rgb; });
}

float TransferFunction::opacity_at(float value) const {
    return interpolate(opacity, value, [](const OpacityPoint& p) { return p.opacity; });
}

float corrected_opacity(float opacity_per_unit, float step_mm, float unit_distance_mm) {
    // [exercise:opacity_correction] the opacity of a step of step_mm (docs/03, eq. 3)
    if (opacity_per_unit >= 1.0f) return 1.0f;
    return 1.0f - std::pow(1.0f - opacity_per_unit, step_mm / unit_distance_mm);
    // [/exercise:opacity_correction] stub: return opacity_per_unit;
}

std::vector<std::string> transfer_function_preset_names() { return {"ct-bone", "grey"}; }

TransferFunction parse_transfer_function(const std::string& text, const std::string& name) {
    TransferFunction tf;
    tf.name = name;
    std::istringstream lines(text);
    std::string line;
    int line_number = 0;
    auto fail = [&](const std::string& what) {
        throw TransferFunctionError(name + ":" + std::to_string(line_number) + ": " + what);
    };
    auto number = [&](std::istringstream& in, const char* what, float lo, float hi) {
        std::string word;
        if (!(in >> word)) fail(std::string("missing ") + what);
        std::size_t used = 0;
        float v = 0.0f;
        try { v = std::stof(word, &used); } catch (const std::exception&) { used = 0; }
        if (used != word.size() || !std::isfinite(v)) fail(std::string(what) + " '" + word + "' is not a finite number");
        if (v < lo || v > hi) {
            char range[64];   // %g: "[0, 1]", not std::to_string's "[0.000000, 1.000000]"
            std::snprintf(range, sizeof range, "[%g, %g]", double(lo), double(hi));
            fail(std::string(what) + " " + word + " is outside " + range);
        }
        return v;
    };
    while (std::getline(lines, line)) {
        ++line_number;
        if (line.find('\0') != std::string::npos) fail("NUL byte in line");
        const std::size_t hash = line.find('#');
        std::istringstream in(line.substr(0, hash));
        std::string keyword;
        if (!(in >> keyword)) continue;   // blank or comment
        constexpr float big = 3.0e38f;
        if (keyword == "unit_distance_mm") {
            tf.unit_distance_mm = number(in, "unit distance", 1e-6f, big);
        } else if (keyword == "opacity") {
            const float value = number(in, "value", -big, big);
            const float alpha = number(in, "opacity", 0.0f, 1.0f);
            if (!tf.opacity.empty() && value < tf.opacity.back().value) fail("opacity points must be in increasing order of value");
            tf.opacity.push_back({value, alpha});
        } else if (keyword == "colour" || keyword == "color") {
            const float value = number(in, "value", -big, big);
            glm::vec3 rgb;
            rgb.r = number(in, "red", 0.0f, 1.0f);
            rgb.g = number(in, "green", 0.0f, 1.0f);
            rgb.b = number(in, "blue", 0.0f, 1.0f);
            if (!tf.colour.empty() && value < tf.colour.back().value) fail("colour points must be in increasing order of value");
            tf.colour.push_back({value, rgb});
        } else {
            fail("unknown keyword '" + keyword + "' (expected unit_distance_mm, opacity or colour)");
        }
        std::string extra;
        if (in >> extra) fail("unexpected '" + extra + "' at the end of the line");
    }
    line_number = 0;
    if (tf.opacity.empty()) throw TransferFunctionError(name + ": no 'opacity VALUE ALPHA' point");
    if (tf.colour.empty()) throw TransferFunctionError(name + ": no 'colour VALUE R G B' point");
    return tf;
}

TransferFunction load_transfer_function(const std::string& preset_or_path) {
    if (preset_or_path == "ct-bone") return parse_transfer_function(kCtBone, "ct-bone");
    if (preset_or_path == "grey") return parse_transfer_function(kGrey, "grey");
    std::ifstream file(preset_or_path, std::ios::binary);
    if (!file) {
        std::string names;
        for (const auto& n : transfer_function_preset_names()) names += (names.empty() ? "" : ", ") + n;
        throw TransferFunctionError(preset_or_path + ": no such file, and not a preset (" + names + ")");
    }
    std::ostringstream text;
    text << file.rdbuf();
    if (text.str().size() > (1u << 20)) throw TransferFunctionError(preset_or_path + ": larger than 1 MiB; not a transfer function");
    return parse_transfer_function(text.str(), preset_or_path);
}

TransferTable::TransferTable(const TransferFunction& tf, float step, float lo, float hi, int entries,
                             bool correct_opacity)
    // An empty range (a constant volume) is widened by 1, or by one float step where lo + 1 == lo.
    : value_lo(lo), value_hi(hi > lo ? hi : std::max(lo + 1.0f, std::nextafter(lo, INFINITY))),
      step_mm(step) {
    opacity_corrected = correct_opacity;
    entries = std::max(entries, 2);
    rgba.resize(std::size_t(entries));
    // In double: value_hi - value_lo may exceed the largest float (docs/hardening.md).
    const double span = double(value_hi) - double(value_lo);
    for (int i = 0; i < entries; ++i) {
        const float value = float(value_lo + span * i / (entries - 1));
        const float alpha_unit = tf.opacity_at(value);
        const float alpha = correct_opacity ? corrected_opacity(alpha_unit, step, tf.unit_distance_mm) : alpha_unit;
        rgba[std::size_t(i)] = glm::vec4(alpha * tf.colour_at(value), alpha);
    }
    index_scale_ = float((entries - 1) / span);
    last_ = float(entries - 1);
    // The first entry anything shows through; below entry (first - 1.5) both entries a lookup
    // interpolates are zero, whatever the rounding of its index.
    std::size_t first_visible = 0;
    while (first_visible < rgba.size() && rgba[first_visible] == glm::vec4(0.0f)) ++first_visible;
    if (first_visible == rgba.size()) invisible_below = INFINITY;   // nothing is visible
    else if (first_visible > 0)
        invisible_below = float(value_lo + span * (double(first_visible) - 1.5) / (entries - 1));
}
