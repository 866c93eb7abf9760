// Exact ray functionals of the built-in analytic volumes, the ground truth of the chapter tests
// (../shared/reference/accuracy.md, section 3).
//
// Everything here is in WORLD coordinates: a ray's origin is in mm, its direction has unit length,
// and t is in mm along it.  Phantom units are 100 mm each (phantoms.h): the ray o + t d in mm is
// the ray (o / 100 - 1) + t (d / 100) in phantom units with the same t, so every t here is in mm
// (with a unit d also a distance in mm; a unit direction in phantom units would measure t / 100).
//
// `spec` is a built-in name with or without its size ("sphere", "sphere:64"); the functionals see
// the analytic function, not a sampled grid, and do not clip to the volume's bounds: pass the
// ray's interval inside the box as [t_begin, t_end] to compare with a renderer.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "camera.h"
#include "phantoms.h"

// Where a ray is inside a convex solid: t_in <= t_out, in mm, over the whole line (t may be < 0).
struct Chord {
    double t_in, t_out;
};

// Chord with one Shepp-Logan ellipsoid, by the numerically stable quadratic (accuracy.md s. 3).
std::optional<Chord> ellipsoid_chord(const Ellipsoid& ellipsoid, const Ray& ray);
// Chord with the sphere of "sphere:N" (radius kSphereRadius about the box centre).
std::optional<Chord> sphere_chord(const Ray& ray);
// Chord with the cube of "box:N" (|u_i| <= 0.5, i.e. [50, 150] mm on each axis), by slabs.
std::optional<Chord> box_chord(const Ray& ray);

// Integral of the value along the ray over [t_begin, t_end] (value * mm).
// sphere, box, shepp-logan: sum of A_k * clipped chord length.  ramp: closed form.
double exact_integral(const std::string& spec, const Ray& ray, double t_begin, double t_end);

// Maximum of the value along the ray over [t_begin, t_end] (exact MIP).
// sphere, box, shepp-logan: the value at the midpoints between sorted chord ends (accuracy.md
// section 3; sets of zero length, such as a tangent point, do not count).  ramp: an endpoint.
double exact_max(const std::string& spec, const Ray& ray, double t_begin, double t_end);

// [t_begin, t_end] cut into intervals of constant value, in order, without gaps; neighbours with
// equal values are merged.  sphere, box and shepp-logan only.
struct PiecewiseSegment {
    double t0, t1;  // mm along the ray
    double value;
};
std::vector<PiecewiseSegment> piecewise_constant_segments(const std::string& spec, const Ray& ray,
                                                          double t_begin, double t_end);

// Emission-absorption along piecewise-constant segments, exactly (accuracy.md section 3):
//   C = sum_j c_j (1 - exp(-tau_j L_j)) prod_{i<j} exp(-tau_i L_i)
//   alpha = 1 - prod_j exp(-tau_j L_j)
// tau_of_value: extinction per mm; colour_of_value: the (non-premultiplied) colour c.
// The returned colour is premultiplied (associated), as a front-to-back renderer accumulates it.
struct EmissionAbsorption {
    glm::dvec3 colour{0.0};  // C, premultiplied
    double alpha = 0.0;
};
EmissionAbsorption exact_emission_absorption(
    const std::vector<PiecewiseSegment>& segments,
    const std::function<double(double)>& tau_of_value,
    const std::function<glm::dvec3(double)>& colour_of_value);

// First hit of the Marschner-Lobb isosurface (accuracy.md section 1, "Ground truth"): the first t
// in [t_begin, t_end] with rho_ML >= iso.  That is t_begin when the ray starts at or above iso,
// else the first upward crossing, bracketed by stepping kMlBracketStepMm and refined by bisection
// to rounding.  +infinity if there is none.  (Two crossings closer than the step, a grazing
// touch, can be missed.)
constexpr double kMlBracketStepMm = 0.05;
double ml_first_crossing(const Ray& ray, double t_begin, double t_end, double iso = 0.5);
