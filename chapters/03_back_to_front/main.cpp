// Chapter 03: transfer function and back-to-front compositing (docs/03_back_to_front.md).
//
// The samples of chapter 02 are now classified: a transfer function gives each value a colour
// and an opacity per unit length (common/transfer_function.h), corrected for the step's length.
// The ray function is emission-absorption ("composite"): walking from the far end of the ray
// towards the eye, each sample is laid over what lies behind it,
//     C'_i = alpha_i c_i + (1 - alpha_i) C'_{i+1},                       (docs/03, eq. 4)
// starting from the black background.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "camera.h"
#include "cli.h"
#include "frame_timer.h"
#include "image.h"
#include "parallel_rows.h"
#include "ray_march.h"
#include "sampler.h"
#include "transfer_function.h"
#include "volume_source.h"

// ---- settings -------------------------------------------------------------------------------
struct Settings {
    CommonOptions common;                  // --volume, --out, --width, ... (common/cli.h)
    std::string interpolation = "linear";  // nearest | linear (docs/02, "Reconstruction")
    std::string ray = "composite";         // composite: the only ray function here (docs/03, eq. 4)
    std::string tf;                        // preset or .tf file; "" = auto
    bool opacity_correction = true;        // --no-opacity-correction: alpha_tf for every step
};

// The transfer function: ct-bone (the benchmark's) on the CT (int16, Hounsfield units), and
// data/tf/phantom.tf, made for values in [0, 1], on anything else.
std::string resolve_tf(const std::string& option, const Volume& volume) {
    if (!option.empty()) return option;
    return volume.type == VoxelType::int16 ? "ct-bone" : VR_TF_DIR "/phantom.tf";
}

// What one ray needs besides its own geometry.
struct RayContext {
    float step_mm;                 // the full step, mm
    const TransferTable* table;    // (alpha_s c, alpha_s) per value for one full step (docs/03, eq. 3)
};

// ---- back-to-front compositing (docs/03, eq. 4-5) --------------------------------------------
// The steps of march() (common/ray_march.h) taken in reverse: first the residual step at the far
// end, then the full steps k = n-1 .. 0, each at the same midpoint march() gives it, so that
// chapter 04 can walk the same samples front to back.  The colour is associated
// (premultiplied): the table holds alpha_s c, so "over" is one multiply-add per channel.
// [quote:back_to_front] back to front: the residual step, then steps n-1 .. 0, each "over" what lies behind
template <class Sample>
glm::vec4 cast_ray(const RayContext& context, const VoxelRay& ray, Sample&& sample, int& samples) {
    const RaySteps steps = ray_steps(ray.length_mm, context.step_mm);
    const glm::vec3 step_voxel = context.step_mm * ray.direction_voxel;   // one full step, voxels
    glm::vec4 behind(0.0f);                     // C' and A' of everything behind: the background
    samples = 0;
    if (steps.residual_mm > 0.0f) {             // the last step, with its own length's opacity
        const float t = float(steps.full_steps) * context.step_mm + 0.5f * steps.residual_mm;
        behind = context.table->lookup_for_length(sample(ray.entry_voxel + t * ray.direction_voxel),
                                                  steps.residual_mm);
        ++samples;
    }
    // [exercise:over] the full steps k = n-1 .. 0 at their midpoints, each "over" what lies behind (eq. 4, 5)
    for (int k = steps.full_steps - 1; k >= 0; --k) {
        const float value = sample(ray.entry_voxel + (float(k) + 0.5f) * step_voxel);
        ++samples;
        if (value < context.table->invisible_below) continue;   // transparent: "over" would change nothing
        const glm::vec4 sample_rgba = context.table->lookup(value);
        behind = sample_rgba + (1.0f - sample_rgba.a) * behind;   // "over" (eq. 4, 5)
    }
    // [/exercise:over]
    return behind;
}
// [/quote:back_to_front]

int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 03: samples classified by a transfer function and composited back to front.",
                 "ch03_back_to_front"};
    add_common_options(app, settings.common, "ch03_back_to_front");
    app.add_option("--interp", settings.interpolation, "reconstruction between voxel centres")
        ->check(CLI::IsMember({"nearest", "linear"}))->capture_default_str();
    app.add_option("--ray", settings.ray, "ray function: composite (emission-absorption, back to front)")
        ->check(CLI::IsMember({"composite"}))->capture_default_str();
    app.add_option("--tf", settings.tf,
                   "transfer function: a preset (ct-bone, grey) or a .tf file (default: ct-bone on "
                   "int16 data such as the CT; data/tf/phantom.tf otherwise)");
    app.add_flag_function("--no-opacity-correction", [&](std::int64_t) { settings.opacity_correction = false; },
                 "use the transfer function's opacity for every step, whatever its length (wrong: "
                 "the picture then changes with --step; for comparison)");

    return run_chapter(app, argc, argv, [&] {
        const CommonOptions& common = settings.common;

        // ---- the volume, the transfer function and the step ------------------------------------
        const Volume volume = open_volume(common.volume);
        const TransferFunction tf = load_transfer_function(resolve_tf(settings.tf, volume));
        const float step_mm = resolve_step_mm(common, volume);   // --step, or by --quality a share of the smallest spacing
        // Tabulated over the volume's values for this step: opacity corrected (eq. 3), colour
        // premultiplied.  Samples never leave [value_min, value_max]: interpolation only averages.
        const TransferTable table(tf, step_mm, volume.value_min, volume.value_max, 4096, settings.opacity_correction);
        const RayContext context{step_mm, &table};

        // ---- the camera -----------------------------------------------------------------------
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(),
                                           common.azimuth_deg, common.elevation_deg, common.fov_deg,
                                           common.width, common.height, common.distance_scale);
        const int threads = resolve_threads(common);

        // ---- one ray per pixel, sampled, classified and composited (docs/03, eq. 3-5) ---------
        // The loop is compiled once per voxel type and reconstruction (visit_voxels), so the
        // per-sample code has no switch and no virtual call.
        Image image(common.width, common.height);
        std::vector<std::uint64_t> samples_per_row(common.height);
        auto render_with = [&](auto&& sample) {
            parallel_rows(common.height, threads, [&](int y) {
                std::uint64_t row_samples = 0;
                for (int x = 0; x < common.width; ++x) {
                    const Ray world_ray = camera.ray_through_pixel(x, y);
                    const VoxelRay ray = voxel_ray(volume, world_ray);   // entry, direction, length
                    glm::vec4 pixel(0.0f);                               // background: black
                    int samples = 0;
                    if (ray.hit) pixel = cast_ray(context, ray, sample, samples);
                    image.at(x, y) = pixel;
                    row_samples += std::uint64_t(samples);
                }
                samples_per_row[y] = row_samples;
            });
        };
        auto render = [&] {
            visit_voxels(volume, [&](const auto* voxels) {
                const VoxelGrid grid(volume, voxels);
                if (settings.interpolation == "linear")
                    render_with([&](glm::vec3 p) { return grid.linear_in_box(p); });
                else
                    render_with([&](glm::vec3 p) { return grid.nearest(p); });
            });
        };

        const auto t0 = std::chrono::steady_clock::now();
        FrameStats stats;
        if (common.frames > 0) stats = time_frames(common.frames, render);
        else render();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::uint64_t samples = 0;
        for (std::uint64_t s : samples_per_row) samples += s;

        // ---- write the image ------------------------------------------------------------------
        write_image(image, common.out);
        if (common.frames > 0) {
            const double ms_per_frame = stats.median_ms > 0.0 ? stats.median_ms : 1e-9;
            std::printf("%s\n", frames_json("03_back_to_front", common.width, common.height, step_mm, threads,
                                            stats, samples,
                                            {{"tf", json_string(tf.name)},
                                             {"interp", json_string(settings.interpolation)},
                                             {"opacity_correction", settings.opacity_correction ? "true" : "false"},
                                             {"msamples_per_s", std::to_string(1e-3 * double(samples) / ms_per_frame)}})
                                    .c_str());
        } else {
            std::printf("ch03: %s, %d x %d rays, step %.4g mm, --tf %s --interp %s%s: %llu samples, %.1f ms -> %s\n",
                        volume.name.c_str(), common.width, common.height, step_mm, tf.name.c_str(),
                        settings.interpolation.c_str(), settings.opacity_correction ? "" : " --no-opacity-correction",
                        (unsigned long long)samples, ms, common.out.c_str());
        }
        return 0;
    });
}
