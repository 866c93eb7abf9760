// Built-in volumes generated in code: every chapter has a default without files, and every
// test has a ground truth (../shared/reference/accuracy.md, sections 1-3).
//
// Phantoms live in "phantom units" u in [-1, 1]^3, the domain the literature uses, placed in
// the world at 100 mm per unit: world position p_mm = (u + 1) * kPhantomMmPerUnit, so the box
// is [0, 200] mm on each axis.  Grids are node-centred (linspace(-1, 1, N)), which matches the
// voxel-centre convention of volume.h: voxel i sits at u = -1 + 2 i / (N - 1).
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "volume.h"

constexpr double kPhantomMmPerUnit = 100.0;

inline glm::dvec3 phantom_unit_from_world(glm::dvec3 p_mm) { return p_mm / kPhantomMmPerUnit - 1.0; }
inline glm::dvec3 phantom_world_from_unit(glm::dvec3 u) { return (u + 1.0) * kPhantomMmPerUnit; }

// ---- analytic signals, in phantom units --------------------------------------------------------
// Solid sphere of radius kSphereRadius at the origin: 1 inside (|u| <= r), 0 outside.
constexpr double kSphereRadius = 0.75;
double sphere_value(glm::dvec3 u);

// Marschner-Lobb, f_M = 6, alpha = 0.25 (accuracy.md section 1); range [0, 1].
double marschner_lobb_value(glm::dvec3 u);
glm::dvec3 marschner_lobb_gradient(glm::dvec3 u);

// The modified 3D Shepp-Logan phantom (Toft intensities, Schabel geometry; accuracy.md s. 2).
struct Ellipsoid {
    double A;            // intensity added inside
    glm::dvec3 semi;     // semi-axes a, b, c
    glm::dvec3 centre;   // (x0, y0, z0), in the rotated frame (see accuracy.md)
    glm::dmat3 R;        // z-x-z Euler rotation: p is inside iff |S^-1 (R p - centre)| <= 1
};
const std::vector<Ellipsoid>& shepp_logan_ellipsoids();
// Sum of A over the ellipsoids containing u.  Summed in integer tenths, so that the empty
// ventricles come out exactly 0 (float 1 - 0.8 - 0.2 is -1.49e-8: accuracy.md section 2).
double shepp_logan_value(glm::dvec3 u);
// Same as above, summed naively in float: kept to show the threshold flip in tests.
float shepp_logan_value_naive_float(glm::dvec3 u);

// ---- built-in volume specs ----------------------------------------------------------------------
// "sphere:N", "shepp-logan:N", "marschner-lobb:N", "ramp:N", "box:N", "aniso-sphere:N".
// Each gives an N^3 float32 grid (aniso-sphere: N x N x max(2, (N + 1) / 2), so about double the
// z spacing) over the phantom box, values in [0, 1]; N is an integer from 2 to 1024, anything
// else throws std::invalid_argument naming the spec.  ramp is (u.x + 1) / 2; box is 1 where
// |u_i| <= 0.5.  is_builtin_volume_spec is true when the part before ':' is one of the names (so
// "sphere:abc" gets a clear error rather than "file not found"); false otherwise.
bool is_builtin_volume_spec(const std::string& spec);
Volume make_builtin_volume(const std::string& spec);

// A built-in volume's analytic function in phantom units (nullptr for unknown names).
using AnalyticFunction = double (*)(glm::dvec3 u);
AnalyticFunction builtin_analytic_function(const std::string& spec);
