// The 1D transfer function: colour and opacity over data values (docs/03_transfer_functions.md).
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

private:
    float index_scale_ = 0.0f;   // (N - 1) / (value_hi - value_lo)
    float last_ = 0.0f;          // N - 1
};
