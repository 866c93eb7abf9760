// Exact ray functionals (ground_truth.h; ../shared/reference/accuracy.md, section 3).
#include "ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace {

// The ray in phantom units with the same parameter t (in mm): u(t) = o_u + t d_u.
glm::dvec3 origin_unit(const Ray& ray) { return phantom_unit_from_world(ray.origin); }
glm::dvec3 direction_unit(const Ray& ray) { return ray.direction / kPhantomMmPerUnit; }
glm::dvec3 point_unit(const Ray& ray, double t) {
    return phantom_unit_from_world(ray.origin + t * ray.direction);
}

std::string spec_name(const std::string& spec) { return spec.substr(0, spec.find(':')); }

// One convex solid met by the ray: where, and what it adds (in integer tenths, so sums are exact).
struct ValuedChord {
    Chord chord;
    int tenths;
};

// The solids of a piecewise-constant built-in volume, as chords along this ray.
std::vector<ValuedChord> valued_chords(const std::string& spec, const Ray& ray) {
    const std::string name = spec_name(spec);
    std::vector<ValuedChord> chords;
    if (name == "sphere" || name == "aniso-sphere") {
        if (auto c = sphere_chord(ray)) chords.push_back({*c, 10});
    } else if (name == "box") {
        if (auto c = box_chord(ray)) chords.push_back({*c, 10});
    } else if (name == "shepp-logan") {
        for (const Ellipsoid& e : shepp_logan_ellipsoids()) {
            if (auto c = ellipsoid_chord(e, ray))
                chords.push_back({*c, int(std::lround(e.A * 10.0))});
        }
    } else {
        throw std::invalid_argument("'" + spec + "' is not piecewise constant: no exact segments");
    }
    return chords;
}

// The value at t: the sum over the chords that contain t.
double value_on_chords(const std::vector<ValuedChord>& chords, double t) {
    int tenths = 0;
    for (const ValuedChord& c : chords)
        if (c.chord.t_in <= t && t <= c.chord.t_out) tenths += c.tenths;
    return tenths / 10.0;
}

void check_interval(const std::string& spec, double t_begin, double t_end) {
    if (!(t_begin <= t_end))
        throw std::invalid_argument("ground truth for '" + spec + "': t_begin > t_end");
}

}  // namespace

// ---- chords -------------------------------------------------------------------------------------

std::optional<Chord> ellipsoid_chord(const Ellipsoid& e, const Ray& ray) {
    // In the ellipsoid's own frame it is the unit sphere (accuracy.md section 3):
    //   P = S^-1 (R o - c),  D = S^-1 R d,  |P + t D|^2 = 1.
    const glm::dvec3 P = (e.R * origin_unit(ray) - e.centre) / e.semi;
    const glm::dvec3 D = (e.R * direction_unit(ray)) / e.semi;
    const double A2 = glm::dot(D, D);
    const double B = glm::dot(P, D);
    const double C0 = glm::dot(P, P) - 1.0;
    const double discriminant = B * B - A2 * C0;
    if (!(discriminant > 0.0)) return std::nullopt;  // a miss (or a touch of zero length)

    // Stable roots: q = -(B + sign(B) sqrt(discriminant)), t1 = q / A2, t2 = C0 / q.
    // No cancellation: B and sign(B) sqrt(...) never have opposite signs.
    const double q = -(B + std::copysign(std::sqrt(discriminant), B));
    double t1 = q / A2;
    double t2 = C0 / q;
    if (t1 > t2) std::swap(t1, t2);
    return Chord{t1, t2};
}

std::optional<Chord> sphere_chord(const Ray& ray) {
    // The sphere is an ellipsoid with equal semi-axes, no rotation, centred at the origin.
    Ellipsoid sphere;
    sphere.A = 1.0;
    sphere.semi = glm::dvec3(kSphereRadius);
    sphere.centre = glm::dvec3(0.0);
    sphere.R = glm::dmat3(1.0);
    return ellipsoid_chord(sphere, ray);
}

std::optional<Chord> box_chord(const Ray& ray) {
    // Slab test in double over the whole line (docs/01, eq. 1-3), cube |u_i| <= 0.5.
    const glm::dvec3 lo = phantom_world_from_unit(glm::dvec3(-0.5));
    const glm::dvec3 hi = phantom_world_from_unit(glm::dvec3(0.5));
    double t_in = -std::numeric_limits<double>::infinity();
    double t_out = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
        const double o = ray.origin[axis], d = ray.direction[axis];
        if (d == 0.0) {
            if (o < lo[axis] || o > hi[axis]) return std::nullopt;
            continue;
        }
        double t0 = (lo[axis] - o) / d, t1 = (hi[axis] - o) / d;
        if (t0 > t1) std::swap(t0, t1);
        t_in = std::max(t_in, t0);
        t_out = std::min(t_out, t1);
    }
    if (t_in > t_out) return std::nullopt;
    return Chord{t_in, t_out};
}

// ---- functionals --------------------------------------------------------------------------------

double exact_integral(const std::string& spec, const Ray& ray, double t_begin, double t_end) {
    check_interval(spec, t_begin, t_end);
    if (spec_name(spec) == "ramp") {
        // Linear along the ray: the integral is the length times the value at the midpoint.
        const AnalyticFunction ramp = builtin_analytic_function("ramp");
        return (t_end - t_begin) * ramp(point_unit(ray, 0.5 * (t_begin + t_end)));
    }
    // X-ray sum (accuracy.md section 3): S = sum_k A_k L_k, each chord clipped to the interval.
    double sum = 0.0;
    for (const ValuedChord& c : valued_chords(spec, ray)) {
        const double length = std::min(c.chord.t_out, t_end) - std::max(c.chord.t_in, t_begin);
        if (length > 0.0) sum += (c.tenths / 10.0) * length;
    }
    return sum;
}

std::vector<PiecewiseSegment> piecewise_constant_segments(const std::string& spec, const Ray& ray,
                                                          double t_begin, double t_end) {
    check_interval(spec, t_begin, t_end);
    const std::vector<ValuedChord> chords = valued_chords(spec, ray);

    // Breakpoints: the interval's ends and every chord end strictly inside it, sorted.
    std::vector<double> cuts{t_begin, t_end};
    for (const ValuedChord& c : chords)
        for (double t : {c.chord.t_in, c.chord.t_out})
            if (t > t_begin && t < t_end) cuts.push_back(t);
    std::sort(cuts.begin(), cuts.end());

    // Between two breakpoints the value is constant: evaluate it at the midpoint.
    std::vector<PiecewiseSegment> segments;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double t0 = cuts[i], t1 = cuts[i + 1];
        if (!(t1 > t0)) continue;  // duplicate breakpoint
        const double value = value_on_chords(chords, 0.5 * (t0 + t1));
        if (!segments.empty() && segments.back().value == value)
            segments.back().t1 = t1;  // same value as the previous piece: extend it
        else
            segments.push_back({t0, t1, value});
    }
    return segments;
}

double exact_max(const std::string& spec, const Ray& ray, double t_begin, double t_end) {
    check_interval(spec, t_begin, t_end);
    if (spec_name(spec) == "ramp") {
        // Linear along the ray: the maximum is at an end.
        const AnalyticFunction ramp = builtin_analytic_function("ramp");
        return std::max(ramp(point_unit(ray, t_begin)), ramp(point_unit(ray, t_end)));
    }
    // Exact MIP (accuracy.md section 3): the largest value over the intervals between breakpoints.
    if (t_begin == t_end) return value_on_chords(valued_chords(spec, ray), t_begin);
    double best = -std::numeric_limits<double>::infinity();
    for (const PiecewiseSegment& s : piecewise_constant_segments(spec, ray, t_begin, t_end))
        best = std::max(best, s.value);
    return best;
}

EmissionAbsorption exact_emission_absorption(
    const std::vector<PiecewiseSegment>& segments,
    const std::function<double(double)>& tau_of_value,
    const std::function<glm::dvec3(double)>& colour_of_value) {
    // Front to back through constant pieces (Max's constant-coefficient solution, section 3):
    // each piece j emits c_j (1 - e^{-tau_j L_j}), dimmed by what lies in front of it.
    EmissionAbsorption result;
    double transmittance = 1.0;  // prod_{i<j} e^{-tau_i L_i}
    for (const PiecewiseSegment& s : segments) {
        const double optical_depth = tau_of_value(s.value) * (s.t1 - s.t0);
        const double opacity = -std::expm1(-optical_depth);  // 1 - e^{-tau L}, accurate when small
        result.colour += transmittance * opacity * colour_of_value(s.value);
        transmittance *= std::exp(-optical_depth);
    }
    result.alpha = 1.0 - transmittance;
    return result;
}

double ml_first_crossing(const Ray& ray, double t_begin, double t_end, double iso) {
    const auto above = [&](double t) { return marschner_lobb_value(point_unit(ray, t)) >= iso; };
    const double none = std::numeric_limits<double>::infinity();
    if (!(t_begin <= t_end)) return none;
    if (above(t_begin)) return t_begin;

    // Bracket: step until the value reaches iso (t = t_begin + n h, no accumulated rounding).
    double lo = t_begin;
    for (long n = 1;; ++n) {
        const double hi = std::min(t_begin + double(n) * kMlBracketStepMm, t_end);
        if (above(hi)) {
            // Bisect: invariant below at lo, at or above at hi; stop when no double lies between.
            double h = hi;
            for (int i = 0; i < 200; ++i) {
                const double mid = lo + 0.5 * (h - lo);
                if (!(mid > lo && mid < h)) break;
                (above(mid) ? h : lo) = mid;
            }
            return h;
        }
        if (hi >= t_end) return none;
        lo = hi;
    }
}
