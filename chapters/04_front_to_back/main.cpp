// Chapter 04: front-to-back compositing and early ray termination (docs/04_front_to_back.md).
//
// The same samples and transfer function as chapter 03, composited from the eye outwards:
//     C' += (1 - A') alpha_i c_i,   A' += (1 - A') alpha_i              (docs/04, eq. 2)
// which gives the same picture (docs/04, eq. 3) but knows, after each sample, how much of what
// lies behind can still show: 1 - A'.  Once A' >= 1 - epsilon the ray stops (--ert), changing
// the pixel by at most epsilon times the brightest colour (docs/04, eq. 5).  Its mirror image:
// a sample in a cell whose voxels the transfer function cannot see is skipped without
// interpolation (docs/04, eq. 6), which leaves the picture exactly as it was.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "camera.h"
#include "cell_max.h"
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
    float ert_epsilon = 1.0f / 512.0f;     // stop at A' >= 1 - epsilon; 0: never (docs/04, eq. 5)
    bool skip_invisible = true;            // --no-skip: interpolate every sample (docs/04, eq. 6)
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
    float opaque_alpha;            // 1 - epsilon: stop there; +infinity without termination
    const float* cell_max;         // largest voxel per cell (common/cell_max.h); null: no skipping
};

// ---- front-to-back compositing, early ray termination (docs/04, eq. 2-5) ------------------------
// march() (common/ray_march.h) gives the samples of chapter 03 in the opposite order, at the same
// positions; the last, residual step is the one shorter than step_mm and gets its own length's
// opacity.  `in_front` holds C' and A' of the samples already taken, associated colour.
// [quote:front_to_back] front to back: each sample "under" what is in front, until nearly opaque
template <class CellIndex, class Sample>
glm::vec4 cast_ray(const RayContext& context, const VoxelRay& ray, CellIndex&& cell_index, Sample&& sample,
                   int& samples) {
    glm::vec4 in_front(0.0f);                   // nothing in front yet
    samples = 0;
    march(ray, context.step_mm, [&](glm::vec3 p, float length_mm) {
        ++samples;
        // An invisible cell: no sample in it can reach the first visible value (eq. 6); the half
        // table entry of margin in invisible_below covers the rounding of interpolation.
        if (context.cell_max && context.cell_max[cell_index(p)] < context.table->invisible_below) return true;
        const float value = sample(p);
        if (value < context.table->invisible_below) return true;   // transparent: nothing to add (docs/03)
        // [exercise:under] the sample's colour and opacity (the residual step's for its own length), "under" (eq. 2)
        const glm::vec4 sample_rgba = length_mm < context.step_mm ? context.table->lookup_for_length(value, length_mm)
                                                                  : context.table->lookup(value);
        in_front += (1.0f - in_front.a) * sample_rgba;   // "under" (eq. 2)
        // [/exercise:under]
        // [exercise:early_termination] go on while the ray is not yet nearly opaque (eq. 5)
        return in_front.a < context.opaque_alpha;        // early ray termination (eq. 5)
        // [/exercise:early_termination] stub: return true;
    });
    return in_front;
}
// [/quote:front_to_back]

int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 04: front-to-back compositing with early ray termination.", "ch04_front_to_back"};
    add_common_options(app, settings.common, "ch04_front_to_back");
    app.add_option("--interp", settings.interpolation, "reconstruction between voxel centres")
        ->check(CLI::IsMember({"nearest", "linear"}))->capture_default_str();
    app.add_option("--ray", settings.ray, "ray function: composite (emission-absorption, front to back)")
        ->check(CLI::IsMember({"composite"}))->capture_default_str();
    app.add_option("--tf", settings.tf,
                   "transfer function: a preset (ct-bone, grey) or a .tf file (default: ct-bone on "
                   "int16 data such as the CT; data/tf/phantom.tf otherwise)");
    app.add_flag_function("--no-opacity-correction", [&](std::int64_t) { settings.opacity_correction = false; },
                 "use the transfer function's opacity for every step, whatever its length (wrong: "
                 "the picture then changes with --step; for comparison)");
    app.add_flag_function("--no-skip", [&](std::int64_t) { settings.skip_invisible = false; },
                 "interpolate every sample, also in cells the transfer function cannot see (the "
                 "same image, slower; for comparison)");
    app.add_option("--ert", settings.ert_epsilon,
                   "early ray termination: stop a ray once its opacity reaches 1 - EPS; the pixel then "
                   "differs by at most EPS times the brightest colour (default 1/512: below half an "
                   "8-bit level); 0: never stop early")
        ->check(number_in(0.0, 1.0))->capture_default_str();

    return run_chapter(app, argc, argv, [&] {
        const CommonOptions& common = settings.common;

        // ---- the volume, the transfer function and the step ------------------------------------
        const Volume volume = open_volume(common.volume);
        const TransferFunction tf = load_transfer_function(resolve_tf(settings.tf, volume));
        const float step_mm = resolve_step_mm(common, volume);   // --step, or by --quality a share of the smallest spacing
        // Tabulated over the volume's values for this step: opacity corrected (eq. 3), colour
        // premultiplied.  Samples never leave [value_min, value_max]: interpolation only averages.
        const TransferTable table(tf, step_mm, volume.value_min, volume.value_max, 4096, settings.opacity_correction);
        // The largest voxel of each cell, made once, for skipping invisible cells (eq. 6).
        const std::vector<float> cell_max = settings.skip_invisible ? largest_voxel_per_cell(volume) : std::vector<float>();
        const RayContext context{step_mm, &table,
                                 settings.ert_epsilon > 0.0f ? 1.0f - settings.ert_epsilon : INFINITY,
                                 cell_max.empty() ? nullptr : cell_max.data()};

        // ---- the camera -----------------------------------------------------------------------
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(),
                                           common.azimuth_deg, common.elevation_deg, common.fov_deg,
                                           common.width, common.height, common.distance_scale);
        const int threads = resolve_threads(common);

        // ---- one ray per pixel, sampled, classified, composited until opaque (docs/04) -------
        // The loop is compiled once per voxel type and reconstruction (visit_voxels), so the
        // per-sample code has no switch and no virtual call.
        Image image(common.width, common.height);
        std::vector<std::uint64_t> samples_per_row(common.height);
        std::vector<std::uint64_t> steps_per_row(common.height);   // what no termination would take
        auto render_with = [&](auto&& cell_index, auto&& sample) {
            parallel_rows(common.height, threads, [&](int y) {
                std::uint64_t row_samples = 0, row_steps = 0;
                for (int x = 0; x < common.width; ++x) {
                    const Ray world_ray = camera.ray_through_pixel(x, y);
                    const VoxelRay ray = voxel_ray(volume, world_ray);   // entry, direction, length
                    glm::vec4 pixel(0.0f);                               // background: black
                    int samples = 0;
                    if (ray.hit) pixel = cast_ray(context, ray, cell_index, sample, samples);
                    image.at(x, y) = pixel;
                    row_samples += std::uint64_t(samples);
                    if (ray.hit) {   // every step of the ray: full ones and the residual (docs/02)
                        const RaySteps steps = ray_steps(ray.length_mm, step_mm);
                        row_steps += std::uint64_t(steps.full_steps) + (steps.residual_mm > 0.0f ? 1u : 0u);
                    }
                }
                samples_per_row[y] = row_samples;
                steps_per_row[y] = row_steps;
            });
        };
        auto render = [&] {
            visit_voxels(volume, [&](const auto* voxels) {
                const VoxelGrid grid(volume, voxels);
                auto cell_index = [&](glm::vec3 p) { return grid.cell_index_in_box(p); };
                if (settings.interpolation == "linear")
                    render_with(cell_index, [&](glm::vec3 p) { return grid.linear_in_box(p); });
                else
                    render_with(cell_index, [&](glm::vec3 p) { return grid.nearest(p); });
            });
        };

        const auto t0 = std::chrono::steady_clock::now();
        FrameStats stats;
        if (common.frames > 0) stats = time_frames(common.frames, render);
        else render();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::uint64_t samples = 0, samples_without_ert = 0;
        for (std::uint64_t s : samples_per_row) samples += s;
        for (std::uint64_t s : steps_per_row) samples_without_ert += s;
        const double ert_speedup = samples > 0 ? double(samples_without_ert) / double(samples) : 1.0;

        // ---- write the image ------------------------------------------------------------------
        write_image(image, common.out);
        if (common.frames > 0) {
            const double ms_per_frame = stats.median_ms > 0.0 ? stats.median_ms : 1e-9;
            std::printf("%s\n", frames_json("04_front_to_back", common.width, common.height, step_mm, threads,
                                            stats, samples,
                                            {{"tf", json_string(tf.name)},
                                             {"interp", json_string(settings.interpolation)},
                                             {"opacity_correction", settings.opacity_correction ? "true" : "false"},
                                             {"ert_epsilon", std::to_string(settings.ert_epsilon)},
                                             {"samples_without_ert", std::to_string(samples_without_ert)},
                                             {"ert_sample_ratio", std::to_string(ert_speedup)},
                                             {"msamples_per_s", std::to_string(1e-3 * double(samples) / ms_per_frame)}})
                                    .c_str());
        } else {
            std::printf("ch04: %s, %d x %d rays, step %.4g mm, --tf %s --interp %s%s --ert %g: %llu samples "
                        "(%llu without termination: %.2fx fewer), %.1f ms -> %s\n",
                        volume.name.c_str(), common.width, common.height, step_mm, tf.name.c_str(),
                        settings.interpolation.c_str(), settings.opacity_correction ? "" : " --no-opacity-correction",
                        settings.ert_epsilon, (unsigned long long)samples, (unsigned long long)samples_without_ert,
                        ert_speedup, ms, common.out.c_str());
        }
        return 0;
    });
}
