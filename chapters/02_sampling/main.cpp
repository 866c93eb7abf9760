// Chapter 02: sampling along the ray, and ray functions (docs/02_sampling.md).
//
// Each ray of chapter 01 is now walked through the box in steps of --step mm.  The volume is
// read at the midpoint of every step (nearest or trilinear reconstruction, common/sampler.h) and
// a ray function reduces the samples to one number: the maximum (MIP), the minimum, the average
// (an X-ray-like picture) or the first crossing of an iso value, shaded as a surface.  A grey
// window maps the number to the pixel.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "camera.h"
#include "cell_max.h"
#include "cli.h"
#include "frame_timer.h"
#include "grey_window.h"
#include "image.h"
#include "parallel_rows.h"
#include "ray_march.h"
#include "sampler.h"
#include "volume_source.h"

// ---- settings -------------------------------------------------------------------------------
enum class RayFunction { max, min, average, first_hit };

struct Settings {
    CommonOptions common;                  // --volume, --out, --width, ... (common/cli.h)
    std::string interpolation = "linear";  // nearest | linear (docs/02, "Reconstruction")
    std::string ray = "max";               // max | min | average | first-hit (docs/02, eq. 3-6)
    std::string window;                    // "LO,HI": data values shown black and white; "" = auto
    std::optional<float> iso;              // first-hit threshold, data units; none = auto
    bool skip = true;                      // --no-skip: MIP interpolates every sample (eq. 8)
};

// The grey window (common/grey_window.h): the CT (int16, Hounsfield units) gets the benchmark's
// 0..2000 HU, any other volume its own value range.  The iso value: 300 HU (bone) on the CT, else
// mid-range.
float resolve_iso(const std::optional<float>& option, const Volume& volume) {
    if (option) return *option;
    return volume.type == VoxelType::int16 ? 300.0f : 0.5f * (volume.value_min + volume.value_max);
}

// What one ray needs besides its own geometry.
struct RayContext {
    RayFunction ray_function;
    float step_mm;              // the full step, mm
    float iso;                  // first-hit threshold, data units
    glm::vec3 voxels_per_mm;    // 1 / spacing: voxel-coordinate gradient -> per-mm gradient
    const float* cell_max;      // largest voxel per cell (common/cell_max.h); MIP only; null: none
    float slack;                // interpolation_slack: rounding above the cell's largest voxel
};

// ---- the ray functions (docs/02, eq. 3-6) -----------------------------------------------------
// Returns the ray's value and counts its samples; `found` is false when the ray took no sample
// (a grazing ray of length 0) or, for first-hit, never reached the iso value.  sample(p) is the
// reconstruction at the positions march() produces, value_at(p) anywhere (clamped to the box),
// cell_index(p) the cell sample(p) reads.
template <class CellIndex, class Sample, class ValueAt>
float cast_ray(const RayContext& context, const VoxelRay& ray, const Ray& world_ray, CellIndex&& cell_index,
               Sample&& sample, ValueAt&& value_at, int& samples, bool& found) {
    samples = 0;
    found = false;
    switch (context.ray_function) {
    // [quote:mip_and_average] two ray functions: the largest sample, and the average over the ray
    case RayFunction::max: {                       // maximum intensity projection (eq. 3)
        float max_value = -INFINITY;
        march(ray, context.step_mm, [&](glm::vec3 p, float) {
            ++samples;
            // A sample cannot beat the maximum when its cell's largest voxel does not (eq. 8).
            if (context.cell_max && context.cell_max[cell_index(p)] + context.slack <= max_value) return true;
            max_value = std::max(max_value, sample(p));
            return true;
        });
        found = samples > 0;
        return max_value;
    }
    case RayFunction::min: {                       // minimum intensity projection (eq. 4)
        float min_value = INFINITY;
        march(ray, context.step_mm, [&](glm::vec3 p, float) {
            min_value = std::min(min_value, sample(p));
            ++samples;
            return true;
        });
        found = samples > 0;
        return min_value;
    }
    case RayFunction::average: {                   // (1/L) * integral of f dt, midpoint rule (eq. 5)
        // [exercise:average] the average over the ray: each sample weighted by its step's length (eq. 5)
        float integral = 0.0f;
        march(ray, context.step_mm, [&](glm::vec3 p, float length_mm) {
            integral += sample(p) * length_mm;
            ++samples;
            return true;
        });
        found = samples > 0;
        return found ? integral / ray.length_mm : 0.0f;
        // [/exercise:average] stub: return 0.0f;
    }
    // [/quote:mip_and_average]
    case RayFunction::first_hit: break;
    }
    // [quote:first_hit] the first sample at or above the iso value, the crossing, the shading
    // First hit (eq. 6): the first sample at or above iso; the crossing is placed by linear
    // interpolation between it and the sample before (the entry point for the first step).
    glm::vec3 previous_p = ray.entry_voxel;
    float previous_value = sample(previous_p);
    glm::vec3 hit_p(0.0f);
    march(ray, context.step_mm, [&](glm::vec3 p, float) {
        const float value = sample(p);
        ++samples;
        if (value >= context.iso) {
            const float w = previous_value >= context.iso ? 0.0f
                                                          : (context.iso - previous_value) / (value - previous_value);
            hit_p = previous_p + w * (p - previous_p);
            found = true;
            return false;                          // stop: the rest of the ray is hidden
        }
        previous_p = p;
        previous_value = value;
        return true;
    });
    if (!found) return 0.0f;
    // Lambert shading with a headlight (eq. 7): the normal is the central-difference gradient
    // (one voxel either side, per mm), lit from the eye; two-sided, so that a surface cut open
    // by the box still shows.
    const glm::vec3 dx(1, 0, 0), dy(0, 1, 0), dz(0, 0, 1);
    const glm::vec3 gradient = 0.5f * context.voxels_per_mm *
        glm::vec3(value_at(hit_p + dx) - value_at(hit_p - dx), value_at(hit_p + dy) - value_at(hit_p - dy),
                  value_at(hit_p + dz) - value_at(hit_p - dz));
    const float gradient_length = glm::length(gradient);
    if (!(gradient_length > 0.0f)) return 1.0f;   // flat: no direction to shade by
    const float lambert = std::abs(glm::dot(gradient / gradient_length, glm::vec3(world_ray.direction)));
    return 0.1f + 0.9f * lambert;
    // [/quote:first_hit]
}

int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 02: rays sampled at a fixed step and reduced by a ray function "
                 "(maximum, minimum, average, first hit).",
                 "ch02_sampling"};
    add_common_options(app, settings.common, "ch02_sampling");
    app.add_option("--interp", settings.interpolation, "reconstruction between voxel centres")
        ->check(CLI::IsMember({"nearest", "linear"}))->capture_default_str();
    app.add_option("--ray", settings.ray,
                   "ray function: max (MIP), min, average (X-ray-like), first-hit (shaded iso surface)")
        ->check(CLI::IsMember({"max", "min", "average", "first-hit"}))->capture_default_str();
    app.add_option("--window", settings.window,
                   "LO,HI: the data values shown black and white (default: 0,2000 on int16 data "
                   "such as the CT, in HU; the volume's value range otherwise)");
    app.add_option("--iso", settings.iso,
                   "first-hit threshold, data units (default: 300 on int16 data such as the CT, "
                   "in HU; the middle of the value range otherwise)")
        ->check(finite_number);
    app.add_flag_function("--no-skip", [&](std::int64_t) { settings.skip = false; },
                 "MIP: interpolate every sample, also where the cell cannot beat the maximum so far "
                 "(the same image, slower; for comparison)");

    return run_chapter(app, argc, argv, [&] {
        const CommonOptions& common = settings.common;

        // ---- the volume, the window and the step ----------------------------------------------
        const Volume volume = open_volume(common.volume);
        const GreyWindow window = resolve_grey_window(settings.window, volume);
        // MIP's shortcut (eq. 8): the largest voxel of each cell, made once.
        const std::vector<float> cell_max =
            settings.ray == "max" && settings.skip ? largest_voxel_per_cell(volume) : std::vector<float>();
        const RayContext context{settings.ray == "max" ? RayFunction::max
                                 : settings.ray == "min" ? RayFunction::min
                                 : settings.ray == "average" ? RayFunction::average
                                                             : RayFunction::first_hit,
                                 resolve_step_mm(common, volume),
                                 resolve_iso(settings.iso, volume), glm::vec3(1.0 / volume.spacing_mm),
                                 cell_max.empty() ? nullptr : cell_max.data(), interpolation_slack(volume)};
        const bool shaded = context.ray_function == RayFunction::first_hit;

        // ---- the camera -----------------------------------------------------------------------
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(),
                                           common.azimuth_deg, common.elevation_deg, common.fov_deg,
                                           common.width, common.height, common.distance_scale);
        const int threads = resolve_threads(common);

        // ---- one ray per pixel, sampled and reduced (docs/02, eq. 1-6) ------------------------
        // The loop is compiled once per voxel type and reconstruction (visit_voxels), so the
        // per-sample code has no switch and no virtual call.
        Image image(common.width, common.height);
        std::vector<std::uint64_t> samples_per_row(common.height);
        auto render_with = [&](auto&& cell_index, auto&& sample, auto&& value_at) {
            parallel_rows(common.height, threads, [&](int y) {
                std::uint64_t row_samples = 0;
                for (int x = 0; x < common.width; ++x) {
                    const Ray world_ray = camera.ray_through_pixel(x, y);
                    const VoxelRay ray = voxel_ray(volume, world_ray);   // entry, direction, length
                    glm::vec4 pixel(0.0f);                               // background: black
                    int samples = 0;
                    bool found = false;
                    if (ray.hit) {
                        const float value = cast_ray(context, ray, world_ray, cell_index, sample, value_at, samples, found);
                        const float grey = shaded ? value : window.grey(value);
                        if (found) pixel = glm::vec4(glm::vec3(grey), 1.0f);
                    }
                    image.at(x, y) = pixel;
                    row_samples += std::uint64_t(samples);
                }
                samples_per_row[y] = row_samples;
            });
        };
        auto render = [&] {
            visit_voxels(volume, [&](const auto* voxels) {
                const VoxelGrid grid(volume, voxels);
                auto cell_index = [&](glm::vec3 p) { return grid.cell_index_in_box(p); };
                if (settings.interpolation == "linear")
                    render_with(cell_index, [&](glm::vec3 p) { return grid.linear_in_box(p); },
                                [&](glm::vec3 p) { return grid.linear(p); });
                else
                    render_with(cell_index, [&](glm::vec3 p) { return grid.nearest(p); },
                                [&](glm::vec3 p) { return grid.nearest(p); });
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
            std::printf("%s\n", frames_json("02_sampling", common.width, common.height, context.step_mm, threads,
                                            stats, samples,
                                            {{"ray", json_string(settings.ray)},
                                             {"interp", json_string(settings.interpolation)},
                                             {"msamples_per_s", std::to_string(1e-3 * double(samples) / ms_per_frame)}})
                                    .c_str());
        } else {
            std::printf("ch02: %s, %d x %d rays, step %.4g mm, --ray %s --interp %s: %llu samples, %.1f ms -> %s\n",
                        volume.name.c_str(), common.width, common.height, context.step_mm, settings.ray.c_str(),
                        settings.interpolation.c_str(), (unsigned long long)samples, ms, common.out.c_str());
        }
        return 0;
    });
}
