// The 1D transfer function: colour and opacity over data values (docs/03_back_to_front.md).
//
// Colour and opacity are separate piecewise-linear functions of the value, each given by points
// (value, ...) in increasing order and held constant beyond its first and last point, as VTK's
// vtkColorTransferFunction and vtkPiecewiseFunction do.
//
// Opacity is per unit length: `opacity` is the opacity of a slab `unit_distance_mm` thick (VTK's
// ScalarOpacityUnitDistance, 1 mm).  A sample that stands for a step of s mm uses the corrected
//     alpha_s = 1 - (1 - alpha) ^ (s / unit_distance_mm)          (docs/03, eq. 3)
// so the picture does not change when the step does.
//
// Text file format (one point a line, '#' starts a comment; see data/tf/*.tf):
//     unit_distance_mm 1
//     opacity VALUE ALPHA          ALPHA in [0, 1]
//     colour  VALUE R G B          R, G, B in [0, 1]
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

struct TransferFunctionError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct TransferFunction {
    struct ColourPoint { float value; glm::vec3 rgb; };
    struct OpacityPoint { float value; float opacity; };

    std::string name;                    // preset name or file path, for messages
    std::vector<ColourPoint> colour;     // increasing values, at least one point
    std::vector<OpacityPoint> opacity;   // increasing values, at least one point
    float unit_distance_mm = 1.0f;       // the slab thickness `opacity` refers to

    glm::vec3 colour_at(float value) const;
    float opacity_at(float value) const;   // per unit_distance_mm, before correction
};

// Opacity of a step of `step_mm`, from an opacity per `unit_distance_mm` (docs/03, eq. 3).
float corrected_opacity(float opacity_per_unit, float step_mm, float unit_distance_mm);

// Names of the presets: "ct-bone" (the VTK benchmark scene's bone), "grey" (0 at <= 0, linear
// to white and opaque at 2000, the benchmark's MIP window as a transfer function).
std::vector<std::string> transfer_function_preset_names();

// A preset by name, or a file by path; throws TransferFunctionError naming the file and line.
TransferFunction load_transfer_function(const std::string& preset_or_path);
TransferFunction parse_transfer_function(const std::string& text, const std::string& name);

// The transfer function tabulated for one step length, for the per-sample loop:
// entry i holds (alpha_s * colour, alpha_s) at value v_i = value_lo + i (value_hi - value_lo)/(N-1),
// and lookup() interpolates linearly between entries (what a GPU's 1D texture does too).
struct TransferTable {
    float value_lo = 0.0f, value_hi = 1.0f;
    float step_mm = 1.0f;
    bool opacity_corrected = true; // false: the entries hold the uncorrected opacity per unit
    // lookup(v) is exactly (0, 0, 0, 0) for every v < invisible_below (half an entry below the
    // last all-zero entry before the first visible one, a margin far above the rounding of the
    // index): such a sample changes nothing when composited, so chapters skip its lookup.
    // -infinity when the first entry is already visible.
    float invisible_below = -INFINITY;
    std::vector<glm::vec4> rgba;   // premultiplied colour and opacity for one step

    TransferTable() = default;
    TransferTable(const TransferFunction& tf, float step_mm, float value_lo, float value_hi,
                  int entries = 4096, bool correct_opacity = true);

    glm::vec4 lookup(float value) const {
        const float u = (value - value_lo) * index_scale_;
        const float clamped = u < 0.0f ? 0.0f : (u > last_ ? last_ : u);
        const int i = int(clamped);
        const int j = i + 1 < int(rgba.size()) ? i + 1 : i;
        const float f = clamped - float(i);
        return rgba[std::size_t(i)] + f * (rgba[std::size_t(j)] - rgba[std::size_t(i)]);
    }

    // The entry for a step of `length_mm` instead of step_mm: the residual last step of a ray
    // (docs/03, "The transfer function and the step").  Its opacity comes from the step's,
    // 1 - (1 - alpha_s)^(length / step), the same correction as eq. 3, and its colour is scaled
    // with it (associated colour, accuracy.md section 4).  Uncorrected tables return the entry.
    glm::vec4 lookup_for_length(float value, float length_mm) const {
        const glm::vec4 entry = lookup(value);
        if (!opacity_corrected || !(entry.a > 0.0f) || entry.a >= 1.0f) return entry;
        const float alpha = -std::expm1(std::log1p(-entry.a) * (length_mm / step_mm));
        return glm::vec4(glm::vec3(entry) * (alpha / entry.a), alpha);
    }

    // lookup()'s two constants, for code that looks up several values at once (chapter 06's four_samples.h).
    float index_scale() const { return index_scale_; }
    float last_index() const { return last_; }

private:
    float index_scale_ = 0.0f;   // (N - 1) / (value_hi - value_lo)
    float last_ = 0.0f;          // N - 1
};
