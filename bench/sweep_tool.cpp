// The speed-vs-accuracy sweep's C++ helper (bench/sweep.py; docs/speed_vs_accuracy.md).
//
//   sweep_tool truth --volume SPEC --ray composite|max|average [--tf NAME] [--window LO,HI]
//                    [camera options] --out T.exr
//       the exact image of an analytic phantom, as the chapters would render it at step -> 0
//       with a perfect reconstruction (tests/support/ground_truth.h, accuracy.md s. 3):
//       composite is Max's emission-absorption integral over the phantom's piecewise-constant
//       segments, through --tf; max the exact maximum along the ray (MIP) and average its chord
//       integral over the ray's length in the box (chapter 02's average), each through the grey
//       --window as chapters 02 and 05 show them.
//   sweep_tool compare A.exr B.exr
//       one JSON line: RMSE, max abs error and PSNR over the RGB channels (the picture on black).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "camera.h"
#include "cli.h"
#include "ground_truth.h"
#include "grey_window.h"
#include "image.h"
#include "parallel_rows.h"
#include "ray_march.h"
#include "transfer_function.h"
#include "volume_source.h"

namespace {

int truth(const CommonOptions& common, const std::string& ray_function, const std::string& tf_name,
          const std::string& window_option) {
    const Volume volume = open_volume(common.volume);   // only its box is used
    const TransferFunction tf = load_transfer_function(tf_name);
    if (ray_function != "composite" && window_option.empty())
        throw std::invalid_argument("--ray " + ray_function + " needs --window LO,HI (the phantom's voxels are not read)");
    const GreyWindow window = ray_function == "composite" ? GreyWindow{} : resolve_grey_window(window_option, volume);
    const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), common.azimuth_deg,
                                       common.elevation_deg, common.fov_deg, common.width, common.height,
                                       common.distance_scale);
    Image image(common.width, common.height);
    parallel_rows(common.height, resolve_threads(common), [&](int y) {
        for (int x = 0; x < common.width; ++x) {
            const Ray ray = camera.ray_through_pixel(x, y);
            const VoxelRay voxel = voxel_ray(volume, ray);   // the interval the chapters march
            if (!voxel.hit) continue;
            const double t0 = voxel.t_near_mm, t1 = voxel.t_near_mm + voxel.length_mm;
            glm::vec4 pixel(0.0f);
            if (ray_function == "max") {
                pixel = glm::vec4(glm::vec3(window.grey(float(exact_max(volume.name, ray, t0, t1)))), 1.0f);
            } else if (ray_function == "average") {
                const double average = exact_integral(volume.name, ray, t0, t1) / (t1 - t0);
                pixel = glm::vec4(glm::vec3(window.grey(float(average))), 1.0f);
            } else {
                const EmissionAbsorption ea = exact_emission_absorption(
                    piecewise_constant_segments(volume.name, ray, t0, t1),
                    [&](double v) {
                        return -std::log(std::max(1.0 - double(tf.opacity_at(float(v))), 1e-300)) / tf.unit_distance_mm;
                    },
                    [&](double v) { return glm::dvec3(tf.colour_at(float(v))); });
                pixel = glm::vec4(glm::vec3(ea.colour), float(ea.alpha));
            }
            image.at(x, y) = pixel;
        }
    });
    write_image(image, common.out);
    return 0;
}

int compare(const std::string& a_path, const std::string& b_path) {
    const Image a = read_image(a_path), b = read_image(b_path);
    if (a.width != b.width || a.height != b.height)
        throw std::runtime_error(a_path + " and " + b_path + " differ in size");
    double sum2 = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = double(a.rgba[i][c]) - double(b.rgba[i][c]);
            sum2 += d * d;
            worst = std::max(worst, std::fabs(d));
        }
    const double rmse = std::sqrt(sum2 / (3.0 * double(a.rgba.size())));
    const double psnr = rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : 999.0;
    std::printf("{\"rmse\": %.9g, \"max\": %.9g, \"psnr\": %.4f}\n", rmse, worst, psnr);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"The speed-vs-accuracy sweep's helper: exact phantom images, image errors.", "sweep_tool"};
    app.require_subcommand(1);
    CommonOptions common;
    std::string ray_function = "composite", tf_name = "ct-bone", window_option, a_path, b_path;
    CLI::App* truth_command = app.add_subcommand("truth", "the exact image of an analytic phantom");
    add_common_options(*truth_command, common, "truth");
    truth_command->add_option("--ray", ray_function, "composite, max or average")
        ->check(CLI::IsMember({"composite", "max", "average"}))->capture_default_str();
    truth_command->add_option("--tf", tf_name, "composite: transfer function, preset or file")->capture_default_str();
    truth_command->add_option("--window", window_option, "max, average: LO,HI, the values shown black and white");
    CLI::App* compare_command = app.add_subcommand("compare", "RMSE / max / PSNR of A against B (RGB)");
    compare_command->add_option("A", a_path)->required();
    compare_command->add_option("B", b_path)->required();
    return run_chapter(app, argc, argv, [&] {
        if (*truth_command) return truth(common, ray_function, tf_name, window_option);
        return compare(a_path, b_path);
    });
}
