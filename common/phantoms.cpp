// Built-in volumes generated in code (phantoms.h; ../shared/reference/accuracy.md, sections 1-2).
#include "phantoms.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "parallel_rows.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

double radians(double degrees) { return degrees * kPi / 180.0; }

}  // namespace

// ---- sphere -------------------------------------------------------------------------------------

double sphere_value(glm::dvec3 u) {
    // Closed ball: the boundary |u| = r counts as inside.
    return glm::dot(u, u) <= kSphereRadius * kSphereRadius ? 1.0 : 0.0;
}

// ---- Marschner-Lobb (accuracy.md section 1) -----------------------------------------------------

namespace {
constexpr double kMlFrequency = 6.0;  // f_M
constexpr double kMlAlpha = 0.25;     // alpha
}  // namespace

double marschner_lobb_value(glm::dvec3 u) {
    // rho_ML = [1 - sin(pi z / 2) + alpha (1 + rho_r(r))] / (2 (1 + alpha)),  r = sqrt(x^2 + y^2)
    // rho_r(r) = cos(2 pi f_M cos(pi r / 2))
    const double r = std::sqrt(u.x * u.x + u.y * u.y);
    const double rho_r = std::cos(2.0 * kPi * kMlFrequency * std::cos(kPi * r / 2.0));
    return (1.0 - std::sin(kPi * u.z / 2.0) + kMlAlpha * (1.0 + rho_r)) / (2.0 * (1.0 + kMlAlpha));
}

glm::dvec3 marschner_lobb_gradient(glm::dvec3 u) {
    // Differentiate the formula above term by term.
    //   d rho / dz = -(pi / 2) cos(pi z / 2) / (2 (1 + alpha))
    //   d rho / dr = alpha * 2 pi f_M sin(2 pi f_M cos(pi r / 2)) * (pi / 2) sin(pi r / 2)
    //                / (2 (1 + alpha))
    //   d r / dx = x / r,  d r / dy = y / r
    // sin(pi r / 2) / r tends to pi / 2 as r -> 0, so the gradient is smooth on the z axis.
    const double denominator = 2.0 * (1.0 + kMlAlpha);
    const double r = std::sqrt(u.x * u.x + u.y * u.y);
    const double sin_over_r = r > 0.0 ? std::sin(kPi * r / 2.0) / r : kPi / 2.0;
    const double ring = kMlAlpha * 2.0 * kPi * kMlFrequency *
                        std::sin(2.0 * kPi * kMlFrequency * std::cos(kPi * r / 2.0)) * (kPi / 2.0) *
                        sin_over_r / denominator;  // (d rho / dr) / r
    const double d_dz = -(kPi / 2.0) * std::cos(kPi * u.z / 2.0) / denominator;
    return {ring * u.x, ring * u.y, d_dz};
}

// ---- Shepp-Logan, modified (accuracy.md section 2) ----------------------------------------------

namespace {

// The z-x-z Euler matrix of accuracy.md section 2, written row by row as printed there.
glm::dmat3 euler_zxz(double phi_deg, double theta_deg, double psi_deg) {
    const double cf = std::cos(radians(phi_deg)), sf = std::sin(radians(phi_deg));
    const double ct = std::cos(radians(theta_deg)), st = std::sin(radians(theta_deg));
    const double cp = std::cos(radians(psi_deg)), sp = std::sin(radians(psi_deg));
    const glm::dvec3 row0(cp * cf - ct * sf * sp, cp * sf + ct * cf * sp, sp * st);
    const glm::dvec3 row1(-sp * cf - ct * sf * cp, -sp * sf + ct * cf * cp, cp * st);
    const glm::dvec3 row2(st * sf, -st * cf, ct);
    // glm matrices are built from columns: the rows make R^T, so transpose.
    return glm::transpose(glm::dmat3(row0, row1, row2));
}

// The ellipsoids plus what the fast value lookup needs: A in integer tenths (exact sums) and a
// world-space bounding box (skip an ellipsoid cheaply when u is far from it).
struct SheppLoganTable {
    std::vector<Ellipsoid> ellipsoids;
    std::vector<int> tenths;
    std::vector<glm::dvec3> box_min, box_max;
};

const SheppLoganTable& shepp_logan_table() {
    static const SheppLoganTable table = [] {
        struct Row { double A, a, b, c, x0, y0, z0, phi, theta, psi; };
        // accuracy.md section 2, the table, row for row (angles in degrees).
        const Row rows[] = {
            {1.0, .6900, .920, .810, 0, 0, 0, 0, 0, 0},
            {-0.8, .6624, .874, .780, 0, -.0184, 0, 0, 0, 0},
            {-0.2, .1100, .310, .220, .22, 0, 0, -18, 0, 10},
            {-0.2, .1600, .410, .280, -.22, 0, 0, 18, 0, 10},
            {0.1, .2100, .250, .410, 0, .35, -.15, 0, 0, 0},
            {0.1, .0460, .046, .050, 0, .1, .25, 0, 0, 0},
            {0.1, .0460, .046, .050, 0, -.1, .25, 0, 0, 0},
            {0.1, .0460, .023, .050, -.08, -.605, 0, 0, 0, 0},
            {0.1, .0230, .023, .020, 0, -.606, 0, 0, 0, 0},
            {0.1, .0230, .046, .020, .06, -.605, 0, 0, 0, 0},
        };
        SheppLoganTable t;
        for (const Row& row : rows) {
            Ellipsoid e;
            e.A = row.A;
            e.semi = {row.a, row.b, row.c};
            e.centre = {row.x0, row.y0, row.z0};
            e.R = euler_zxz(row.phi, row.theta, row.psi);
            t.ellipsoids.push_back(e);
            t.tenths.push_back(int(std::lround(row.A * 10.0)));
            // Bounding box: inside points are p = R^T (centre + S q) with |q| <= 1, so along world
            // axis i the half extent is sqrt(sum_j (R_ji s_j)^2) about the world centre R^T c.
            // A small margin keeps the box conservative against rounding.
            const glm::dvec3 world_centre = glm::transpose(e.R) * e.centre;
            glm::dvec3 half;
            for (int i = 0; i < 3; ++i) {
                double sum = 0.0;
                for (int j = 0; j < 3; ++j) {
                    const double v = e.R[i][j] * e.semi[j];  // glm: R[column][row] = R_ji
                    sum += v * v;
                }
                half[i] = std::sqrt(sum) + 1e-9;
            }
            t.box_min.push_back(world_centre - half);
            t.box_max.push_back(world_centre + half);
        }
        return t;
    }();
    return table;
}

// Membership (accuracy.md section 2): sum_i ((R p)_i - c_i)^2 / s_i^2 <= 1.
bool inside_ellipsoid(const Ellipsoid& e, glm::dvec3 u) {
    const glm::dvec3 q = (e.R * u - e.centre) / e.semi;
    return glm::dot(q, q) <= 1.0;
}

bool inside_box(glm::dvec3 u, glm::dvec3 lo, glm::dvec3 hi) {
    return u.x >= lo.x && u.x <= hi.x && u.y >= lo.y && u.y <= hi.y && u.z >= lo.z && u.z <= hi.z;
}

}  // namespace

const std::vector<Ellipsoid>& shepp_logan_ellipsoids() { return shepp_logan_table().ellipsoids; }

double shepp_logan_value(glm::dvec3 u) {
    // Sum A over the ellipsoids containing u, in integer tenths: 10 - 8 - 2 is exactly 0.
    const SheppLoganTable& t = shepp_logan_table();
    int tenths = 0;
    for (std::size_t k = 0; k < t.ellipsoids.size(); ++k) {
        if (!inside_box(u, t.box_min[k], t.box_max[k])) continue;  // cheap rejection first
        if (inside_ellipsoid(t.ellipsoids[k], u)) tenths += t.tenths[k];
    }
    return tenths / 10.0;
}

float shepp_logan_value_naive_float(glm::dvec3 u) {
    // The naive sum, in float: 1 - 0.8 - 0.2 comes out as -1.49e-8 (accuracy.md section 2).
    float sum = 0.0f;
    for (const Ellipsoid& e : shepp_logan_ellipsoids())
        if (inside_ellipsoid(e, u)) sum += float(e.A);
    return sum;
}

// ---- ramp and box (test signals with trivial ground truth) --------------------------------------

namespace {

double ramp_value(glm::dvec3 u) { return (u.x + 1.0) / 2.0; }  // 0 at x = -1, 1 at x = +1

double box_value(glm::dvec3 u) {
    return std::abs(u.x) <= 0.5 && std::abs(u.y) <= 0.5 && std::abs(u.z) <= 0.5 ? 1.0 : 0.0;
}

}  // namespace

// ---- built-in volume specs ----------------------------------------------------------------------

namespace {

constexpr int kMinSize = 2;     // a grid needs both ends
constexpr int kMaxSize = 1024;  // 1024^3 float32 is already 4 GiB

struct BuiltinVolume {
    const char* name;
    AnalyticFunction function;
    bool half_z;  // aniso-sphere: about half as many slices, spaced twice as far apart
};

const BuiltinVolume kBuiltins[] = {
    {"sphere", sphere_value, false},
    {"shepp-logan", shepp_logan_value, false},
    {"marschner-lobb", marschner_lobb_value, false},
    {"ramp", ramp_value, false},
    {"box", box_value, false},
    {"aniso-sphere", sphere_value, true},
};

std::string spec_name(const std::string& spec) { return spec.substr(0, spec.find(':')); }

const BuiltinVolume* find_builtin(const std::string& spec) {
    const std::string name = spec_name(spec);
    for (const BuiltinVolume& b : kBuiltins)
        if (name == b.name) return &b;
    return nullptr;
}

[[noreturn]] void throw_bad_spec(const std::string& spec, const std::string& why) {
    std::string names;
    for (const BuiltinVolume& b : kBuiltins) {
        if (!names.empty()) names += ", ";
        names += b.name;
    }
    throw std::invalid_argument("bad built-in volume spec '" + spec + "': " + why +
                                "; expected NAME:N with N an integer from " +
                                std::to_string(kMinSize) + " to " + std::to_string(kMaxSize) +
                                " and NAME one of " + names);
}

// N after the ':': digits only (no sign, spaces or suffix), in [kMinSize, kMaxSize].
int parse_size(const std::string& spec) {
    const std::size_t colon = spec.find(':');
    if (colon == std::string::npos) throw_bad_spec(spec, "no size given");
    const std::string digits = spec.substr(colon + 1);
    if (digits.empty()) throw_bad_spec(spec, "no size given");
    long n = 0;
    for (char ch : digits) {
        if (ch < '0' || ch > '9') throw_bad_spec(spec, "the size is not a whole number");
        n = std::min(10L * n + (ch - '0'), 1L + kMaxSize);  // saturate: no overflow
    }
    if (n < kMinSize || n > kMaxSize) throw_bad_spec(spec, "the size is out of range");
    return int(n);
}

// Node-centred grid (phantoms.h): node i of n sits at u = -1 + 2 i / (n - 1).
double node_unit(int i, int n) { return -1.0 + 2.0 * double(i) / double(n - 1); }

}  // namespace

bool is_builtin_volume_spec(const std::string& spec) { return find_builtin(spec) != nullptr; }

AnalyticFunction builtin_analytic_function(const std::string& spec) {
    const BuiltinVolume* builtin = find_builtin(spec);
    return builtin ? builtin->function : nullptr;
}

Volume make_builtin_volume(const std::string& spec) {
    const BuiltinVolume* builtin = find_builtin(spec);
    if (!builtin) throw_bad_spec(spec, "unknown name");
    const int n = parse_size(spec);

    // Grid shape; every axis spans the phantom box [0, 200] mm, so spacing = 200 / (n - 1).
    const glm::ivec3 dims(n, n, builtin->half_z ? std::max(2, (n + 1) / 2) : n);
    const glm::dvec3 spacing_mm = 2.0 * kPhantomMmPerUnit / glm::dvec3(dims - 1);
    Volume volume = make_volume(spec, dims, spacing_mm, VoxelType::float32);

    // Sample the analytic function at every voxel centre (no supersampling), a z slice per task.
    const AnalyticFunction f = builtin->function;
    float* voxels = volume.voxels<float>();
    parallel_rows(dims.z, default_thread_count(), [&](int k) {
        const double z = node_unit(k, dims.z);
        for (int j = 0; j < dims.y; ++j) {
            const double y = node_unit(j, dims.y);
            for (int i = 0; i < dims.x; ++i)
                voxels[volume.index(i, j, k)] = float(f({node_unit(i, dims.x), y, z}));
        }
    });
    volume.update_value_range();
    return volume;
}
