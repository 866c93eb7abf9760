// Chapter 05: making it right (docs/05_making_it_right.md).
//
// Chapter 04's front-to-back loop with three fixes for what a fixed step gets wrong:
//  * jitter (--jitter): each ray's samples move by a per-pixel offset from a hash of the pixel,
//    never of time, so wood-grain rings become fine noise (docs/05, eq. 1; common/jitter.h);
//  * shading (--shade): Blinn-Phong with a headlight on the central-difference gradient, gated
//    where the gradient is too small to have a direction (docs/05, eq. 3-4; common/shading.h);
//  * pre-integration (--preintegrate): the transfer function integrated between two samples,
//    for every pair of values, so a big step no longer misses thin features (docs/05, eq. 5-6;
//    common/preintegration.h).
// And chapter 02's maximum intensity projection (--ray max), jittered too.
// With --jitter off, --start-offset puts every ray's samples at one fraction of their steps
// (0.5: chapter 04's midpoints; for comparison, docs/05 "Where in its step the sample sits").
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera.h"
#include "cell_max.h"
#include "cli.h"
#include "frame_timer.h"
#include "grey_window.h"
#include "image.h"
#include "jitter.h"
#include "parallel_rows.h"
#include "preintegration.h"
#include "ray_march.h"
#include "sampler.h"
#include "shading.h"
#include "transfer_function.h"
#include "volume_source.h"

// ---- settings -------------------------------------------------------------------------------
struct Settings {
    CommonOptions common;                  // --volume, --out, --width, ... (common/cli.h)
    std::string interpolation = "linear";  // nearest | linear (docs/02, "Reconstruction")
    std::string ray = "composite";         // composite (docs/03, eq. 4) | max (docs/02, eq. 3)
    std::string tf;                        // preset or .tf file; "" = auto
    bool opacity_correction = true;        // --no-opacity-correction: alpha_tf for every step
    float ert_epsilon = 1.0f / 512.0f;     // stop at A' >= 1 - epsilon; 0: never (docs/04, eq. 5)
    bool skip_invisible = true;            // --no-skip: interpolate every sample (docs/04, eq. 6)
    std::string jitter = "on";             // on: per-pixel sample offset (eq. 1) | off: chapter 04's
    float start_offset = 0.5f;             // --jitter off: each step's sample at this fraction of it
    bool shade = false;                    // --shade: headlight Blinn-Phong (eq. 4)
    bool preintegrate = false;             // --preintegrate: 2D pre-integrated table (eq. 5-6)
    float gradient_floor = 1e-3f;          // no shading below this |gradient|: value range per voxel
    std::string window;                    // --ray max: "LO,HI" shown black and white; "" = auto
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
    const PreIntegrationTable* preintegrated;   // per (front, back) value pair (eq. 5-6); or none
    const ShadingSettings* shading;             // lighting (eq. 4); or none
};

// ---- front-to-back compositing, early ray termination (docs/04, eq. 2-5) ------------------------
// Chapter 04's loop, the samples of each step at fraction `offset` of it (0.5: the midpoints of
// chapter 04; a pixel's jitter, eq. 1).  With shading each sample's colour is lit by its
// gradient (eq. 4); with pre-integration the loop walks the segments between samples and looks
// each up by the values at its two ends (eq. 5-6).  `in_front` holds C' and A', associated colour.
template <class CellIndex, class Sample, class Gradient>
glm::vec4 cast_ray(const RayContext& context, const VoxelRay& ray, glm::vec3 view_direction, float offset,
                   CellIndex&& cell_index, Sample&& sample, Gradient&& gradient, int& samples) {
    glm::vec4 in_front(0.0f);                   // nothing in front yet
    samples = 0;
    auto lit = [&](glm::vec4 rgba, glm::vec3 p) {   // the colour c = rgba / alpha, shaded (eq. 4)
        if (!context.shading || !(rgba.a > 0.0f)) return rgba;
        const glm::vec3 c = shade_headlight(glm::vec3(rgba) / rgba.a, gradient(p), view_direction, *context.shading);
        return glm::vec4(c * rgba.a, rgba.a);
    };
    // [quote:preintegrated_loop] pre-integration: a segment per step, looked up by its two end values
    if (context.preintegrated) {                // every end value is needed: nothing is skipped
        float s_front = sample(ray.entry_voxel);
        march_segments(ray, context.step_mm, offset, [&](glm::vec3 p, float length_mm) {
            const float s_back = sample(p);
            in_front += (1.0f - in_front.a) * lit(context.preintegrated->lookup(s_front, s_back, length_mm), p);
            s_front = s_back;
            ++samples;
            return in_front.a < context.opaque_alpha;    // early ray termination (docs/04, eq. 5)
        });
        return in_front;
    }
    // [/quote:preintegrated_loop]
    march_with_offset(ray, context.step_mm, offset, [&](glm::vec3 p, float length_mm) {
        ++samples;
        // An invisible cell: no sample in it can reach the first visible value (docs/04, eq. 6); the half
        // table entry of margin in invisible_below covers the rounding of interpolation.
        if (context.cell_max && context.cell_max[cell_index(p)] < context.table->invisible_below) return true;
        const float value = sample(p);
        if (value < context.table->invisible_below) return true;   // transparent: nothing to add (docs/03)
        const glm::vec4 sample_rgba = length_mm < context.step_mm ? context.table->lookup_for_length(value, length_mm)
                                                                  : context.table->lookup(value);
        in_front += (1.0f - in_front.a) * lit(sample_rgba, p);   // "under" (docs/04, eq. 2)
        return in_front.a < context.opaque_alpha;        // early ray termination (docs/04, eq. 5)
    });
    return in_front;
}

// ---- maximum intensity projection (docs/02, eq. 3), at the jittered positions --------------------
template <class Sample>
float cast_max(const VoxelRay& ray, float step_mm, float offset, Sample&& sample, int& samples) {
    float max_value = -INFINITY;
    samples = 0;
    march_with_offset(ray, step_mm, offset, [&](glm::vec3 p, float) {
        max_value = std::max(max_value, sample(p));
        ++samples;
        return true;
    });
    return max_value;
}

int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 05: jitter, shading and pre-integration on chapter 04's front-to-back loop.",
                 "ch05_making_it_right"};
    add_common_options(app, settings.common, "ch05_making_it_right");
    app.add_option("--interp", settings.interpolation, "reconstruction between voxel centres")
        ->check(CLI::IsMember({"nearest", "linear"}))->capture_default_str();
    app.add_option("--ray", settings.ray, "ray function: composite (emission-absorption, front to back) "
                   "or max (maximum intensity projection, grey --window)")
        ->check(CLI::IsMember({"composite", "max"}))->capture_default_str();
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

    app.add_option("--jitter", settings.jitter,
                   "on: move each ray's samples by an offset hashed from its pixel (no wood grain; the "
                   "same image every run); off: chapter 04's samples exactly")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--start-offset", settings.start_offset,
                   "with --jitter off: each step's sample at this fraction of the step, the same for every ray "
                   "(default 0.5: chapter 04's midpoints; 0 or 1: the steps' ends, a first-order rule; for comparison)")
        ->check(number_in(0.0, 1.0))->capture_default_str();
    app.add_flag("--shade", settings.shade, "light each sample by Blinn-Phong with a headlight (composite)");
    app.add_flag("--preintegrate", settings.preintegrate,
                 "classify segments between samples by a pre-integrated 2D table (composite)");
    app.add_option("--window", settings.window,
                   "--ray max: LO,HI, the data values shown black and white (default: 0,2000 on int16 "
                   "data such as the CT; the volume's value range otherwise)");

    return run_chapter(app, argc, argv, [&] {
        const CommonOptions& common = settings.common;
        if (settings.jitter == "on" && app.count("--start-offset") > 0)
            throw std::invalid_argument("--start-offset needs --jitter off (jitter gives every ray its own offset)");

        // ---- the volume, the transfer function and the step ------------------------------------
        const Volume volume = open_volume(common.volume);
        const TransferFunction tf = load_transfer_function(resolve_tf(settings.tf, volume));
        const double smallest_spacing = std::min({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z});
        const float step_mm = resolve_step_mm(common, volume);   // --step, or by --quality a share of the smallest spacing
        // Tabulated over the volume's values for this step: opacity corrected (docs/03, eq. 3), colour
        // premultiplied.  Samples never leave [value_min, value_max]: interpolation only averages.
        const TransferTable table(tf, step_mm, volume.value_min, volume.value_max, 4096, settings.opacity_correction);
        // The largest voxel of each cell, made once, for skipping invisible cells (docs/04, eq. 6).
        const std::vector<float> cell_max = settings.skip_invisible ? largest_voxel_per_cell(volume) : std::vector<float>();
        // Pre-integration: every (front, back) pair over the same values, for this step (eq. 5-6).
        const bool mip = settings.ray == "max";
        PreIntegrationTable preintegrated;
        if (settings.preintegrate && !mip) preintegrated = PreIntegrationTable(tf, step_mm, volume.value_min, volume.value_max);
        ShadingSettings shading;   // VTK's coefficients; the floor in value units per mm (eq. 3)
        shading.gradient_floor_per_mm = settings.gradient_floor * (volume.value_max - volume.value_min) / float(smallest_spacing);
        const RayContext context{step_mm, &table,
                                 settings.ert_epsilon > 0.0f ? 1.0f - settings.ert_epsilon : INFINITY,
                                 cell_max.empty() ? nullptr : cell_max.data(),
                                 settings.preintegrate && !mip ? &preintegrated : nullptr,
                                 settings.shade && !mip ? &shading : nullptr};
        const GreyWindow window = resolve_grey_window(settings.window, volume);
        const glm::vec3 spacing(volume.spacing_mm);

        // ---- the camera -----------------------------------------------------------------------
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(),
                                           common.azimuth_deg, common.elevation_deg, common.fov_deg,
                                           common.width, common.height, common.distance_scale);
        const int threads = resolve_threads(common);

        // ---- one ray per pixel, jittered, sampled, classified, shaded, composited (docs/05) ---
        // The loop is compiled once per voxel type and reconstruction (visit_voxels), so the
        // per-sample code has no switch and no virtual call.
        Image image(common.width, common.height);
        std::vector<std::uint64_t> samples_per_row(common.height);
        std::vector<std::uint64_t> steps_per_row(common.height);   // what no termination would take
        auto render_with = [&](auto&& cell_index, auto&& sample, auto&& gradient) {
            parallel_rows(common.height, threads, [&](int y) {
                std::uint64_t row_samples = 0, row_steps = 0;
                for (int x = 0; x < common.width; ++x) {
                    const Ray world_ray = camera.ray_through_pixel(x, y);
                    const VoxelRay ray = voxel_ray(volume, world_ray);   // entry, direction, length
                    glm::vec4 pixel(0.0f);                               // background: black
                    int samples = 0;
                    const float offset = settings.jitter == "on" ? pixel_jitter(x, y) : settings.start_offset;   // eq. 1
                    if (ray.hit && mip) {
                        const float value = cast_max(ray, step_mm, offset, sample, samples);
                        if (samples > 0) pixel = glm::vec4(glm::vec3(window.grey(value)), 1.0f);
                    } else if (ray.hit) {
                        pixel = cast_ray(context, ray, glm::vec3(world_ray.direction), offset, cell_index, sample,
                                         gradient, samples);
                    }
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
                const Interpolation interpolation = settings.interpolation == "linear" ? Interpolation::linear
                                                                                       : Interpolation::nearest;
                auto gradient = [&](glm::vec3 p) { return gradient_per_mm(grid, p, interpolation, spacing); };
                if (settings.interpolation == "linear")
                    render_with(cell_index, [&](glm::vec3 p) { return grid.linear_in_box(p); }, gradient);
                else
                    render_with(cell_index, [&](glm::vec3 p) { return grid.nearest(p); }, gradient);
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
            std::printf("%s\n", frames_json("05_making_it_right", common.width, common.height, step_mm, threads,
                                            stats, samples,
                                            {{"tf", json_string(tf.name)},
                                             {"interp", json_string(settings.interpolation)},
                                             {"opacity_correction", settings.opacity_correction ? "true" : "false"},
                                             {"ert_epsilon", std::to_string(settings.ert_epsilon)},
                                             {"ray", json_string(settings.ray)},
                                             {"jitter", json_string(settings.jitter)},
                                             {"start_offset", settings.jitter == "on" ? "null" : std::to_string(settings.start_offset)},
                                             {"shade", settings.shade ? "true" : "false"},
                                             {"preintegrate", settings.preintegrate ? "true" : "false"},
                                             {"samples_without_ert", std::to_string(samples_without_ert)},
                                             {"ert_sample_ratio", std::to_string(ert_speedup)},
                                             {"msamples_per_s", std::to_string(1e-3 * double(samples) / ms_per_frame)}})
                                    .c_str());
        } else {
            char offset_text[40] = "";
            if (settings.jitter == "off") std::snprintf(offset_text, sizeof offset_text, " --start-offset %g", settings.start_offset);
            std::printf("ch05: %s, %d x %d rays, step %.4g mm, --ray %s --tf %s --interp %s%s --ert %g --jitter %s%s%s%s: "
                        "%llu samples (%llu without termination: %.2fx fewer), %.1f ms -> %s\n",
                        volume.name.c_str(), common.width, common.height, step_mm, settings.ray.c_str(), tf.name.c_str(),
                        settings.interpolation.c_str(), settings.opacity_correction ? "" : " --no-opacity-correction",
                        settings.ert_epsilon, settings.jitter.c_str(),
                        offset_text,
                        settings.shade ? " --shade" : "",
                        settings.preintegrate ? " --preintegrate" : "",
                        (unsigned long long)samples, (unsigned long long)samples_without_ert,
                        ert_speedup, ms, common.out.c_str());
        }
        return 0;
    });
}
