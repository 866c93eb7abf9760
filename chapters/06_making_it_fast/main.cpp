// Chapter 06: making it fast (docs/06_making_it_fast.md).
//
// Chapter 04's image, computed faster (and chapter 02's MIP, --ray max):
//  * empty-space skipping: the volume is cut into macro cells with their value ranges
//    (common/macro_cells.h); a ray walks them and leaves out, without reading them, the samples
//    of cells that cannot change its pixel: for composite, where the transfer function is zero
//    over the whole range; for MIP, where no value exceeds the maximum so far (docs/06, eq. 1-2);
//    across boxes of such cells it leaps (eq. 3); inside the cells it samples, chapter 04's test
//    of each sample's voxel cell, as one bit per cell (eq. 5; for MIP, a byte: eq. 8); and each
//    ray starts and stops where it can first and last meet a cell to sample, from the cells' boxes
//    drawn into the image (common/ray_bounds.h, eq. 6); from there (or, without bounds, once a ray
//    has met the object) it steps sample by sample, and, without bounds, walks again after a run
//    of samples that cannot show (eq. 7; between its bounds a ray does not walk at all, eq. 7', 8'), four
//    samples at a time in SSE2's lanes ("Four samples at a time", four_samples.h).  No sample
//    moves, so the image is chapter 04's bit for bit (chapter 05's with --jitter off, for MIP with
//    --refine-peak off);
//  * early ray termination, as in chapter 04; for MIP, once the maximum reaches white;
//  * threads on tiles of 32 x 32 pixels instead of rows (docs/06, "Tiles");
//  * and one thing for accuracy, bought cheaply: MIP's peak refined by two more samples a quarter
//    step either side of the brightest one (eq. 4), halving the error of a given step.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "camera.h"
#include "cell_max.h"
#include "cli.h"
#include "four_samples.h"
#include "frame_timer.h"
#include "grey_window.h"
#include "image.h"
#include "macro_cells.h"
#include "parallel_rows.h"
#include "ray_bounds.h"
#include "ray_march.h"
#include "sampler.h"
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
    std::string skip = "leap";             // leap: cells, and leaps across empty boxes | cells | off
    std::string ray_bounds = "on";         // on: each ray only between its first and last cell to sample (eq. 6)
    std::string after_hit = "samples";     // samples: after a ray's first hit, sample by sample (eq. 7) | cells
    std::string approach = "step";         // step: with ray bounds, sample by sample between them (eq. 7', 8') | walk
    std::string simd = "on";               // on: sample by sample, four at a time in SSE2 lanes | off: one at a time
    int cell_voxels = 4;                   // macro cell side, voxels (docs/06, "What it saves, measured")
    std::string tiles = "on";              // on: threads take square tiles | off: rows, as chapter 04
    int tile_pixels = 32;                  // the tiles' side, pixels (docs/06, "Tiles")
    std::string window;                    // --ray max: "LO,HI" shown black and white; "" = auto
    std::string refine_peak = "on";        // --ray max: probe a quarter step either side of the peak (eq. 4)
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
    const MacroCells* cells;       // value range per macro cell (common/macro_cells.h)
    const std::vector<std::uint8_t>& visible;   // per macro cell: the table shows some value in it
    const std::vector<std::uint8_t>* distance;  // per cell: cells to the nearest one to sample; or none
    const VisibleCellBits* voxel_cells;         // per voxel cell: may a sample in it show? or none
    const CellMaxLevels* cell_levels;           // --ray max: per voxel cell, its largest voxel's level (eq. 8); or none
    bool step_after_hit;           // after a ray's first sample that may show: sample by sample (eq. 7)
    bool step_from_bounds;         // and from where the ray's bounds begin, without walking to the hit (eq. 7')
    bool skip;                     // false: no cell is skipped (for comparison)
    GreyWindow window;             // --ray max: black and white
    bool refine_peak;              // --ray max: probe either side of the brightest sample (eq. 4)
};

// After how many samples in a row that cannot show a ray walks the macro cells again (eq. 7).
constexpr int kWalkAgain = 16;

// ---- front-to-back compositing over the cells that can show (docs/06, eq. 1, 7) -----------------
// Chapter 04's samples at the same positions, numbered (MarchSamples, common/macro_cells.h).
// march_skipping walks the macro cells along the ray, over [range.t_begin, range.t_end] (eq. 6),
// and hands over only the samples of cells whose value range the transfer function shows; the
// others would each add (0, 0, 0, 0).  Of those, a sample whose eight voxels are all below the
// first visible value is not interpolated (eq. 5).  Once a ray has met a sample that passes that
// test it is at the object, where nearly every cell is sampled and the walk only costs: from
// there on it takes chapter 04's loop, sample by sample with the same test, until kWalkAgain
// samples in a row fail it, and then walks again (eq. 7).  Either way the samples added are the
// same, so the image stays chapter 04's.
// [[gnu::flatten]] inlines everything the loop calls (the interpolation, the table lookup): without
// it GCC calls them and saves and restores registers around every sample (measured: 0.87 of the
// time with it).  Inlining does not change the arithmetic, so the image stays the same.
// [quote:skipping_loop] chapter 04's loop, over the samples of the cells that can show
// `grid` (trilinear only; or none): take the stepping's samples four at a time (four_samples.h).
template <class Sample, class CellOf, class T>
[[gnu::flatten]] glm::vec4 cast_ray(const RayContext& context, const VoxelRay& ray, WalkRange range, Sample&& sample,
                                    CellOf&& cell_of, const VoxelGrid<T>* grid, int& samples) {
    glm::vec4 in_front(0.0f);                   // nothing in front yet
    int read = 0;                               // samples read (a local: it stays in a register)
    const MarchSamples steps(ray, context.step_mm);   // march()'s samples, by number
    // Chapter 04's loop body for sample k at p, in voxel cell `cell`: false once the ray is opaque.
    auto add_value = [&](int k, float value) {   // sample k's value
        ++read;
        if (value < context.table->invisible_below) return true;   // transparent: nothing to add (docs/03)
        const glm::vec4 sample_rgba = k < steps.steps.full_steps ? context.table->lookup(value)
                                                                 : context.table->lookup_for_length(value, steps.length_mm(k));
        in_front += (1.0f - in_front.a) * sample_rgba;   // "under" (docs/04, eq. 2)
        return in_front.a < context.opaque_alpha;        // early ray termination (docs/04, eq. 5)
    };
    auto add_sample = [&](int k, glm::vec3 p, const auto& cell) { return add_value(k, sample(p, cell)); };
    // The walk hands over samples from k_first on (after a stretch sample by sample, from where it ended).
    int k_first = 0;
    float t_walk = range.t_begin;
    // Where the ray has bounds (eq. 6; t_end is then finite) it starts sample by sample right at
    // t_begin, where it can first meet a cell to sample: the bounds put it near the object, and
    // stepping there costs less than walking the cells to the first sample that may show (eq. 7').
    bool step_first = context.step_from_bounds && std::isfinite(range.t_end);
    // From there it never walks again: four samples' bit tests at a time cost less than the walk's
    // cells, even through the air of a cavity (eq. 7').  Otherwise it walks after kWalkAgain misses.
    const int walk_again = step_first ? INT_MAX : kWalkAgain;
    const WalkRange::Samples between = range.samples(context.step_mm, steps.count);   // the samples between the bounds
    for (bool opaque = false; !opaque;) {
        int k_hit = -1;                         // from this sample on, sample by sample
        if (step_first) {   // the first sample at or after t_begin, or one before it (a skipped one: it adds 0)
            step_first = false;
            k_hit = between.k_begin;
        } else {   // walk the cells to the first sample that may show
            march_skipping(*context.cells, steps, [&](std::size_t cell) { return context.skip && !context.visible[cell]; },
                           [&](int k_begin, int k_end) {
                for (int k = std::max(k_begin, k_first); k < k_end; ++k) {
                    const glm::vec3 p = steps.position(k);
                    const auto cell = cell_of(p);                                  // its voxel cell, found once
                    if (context.voxel_cells && !context.voxel_cells->may_show(cell.index)) continue;   // its 8 voxels: invisible (eq. 5)
                    if (!add_sample(k, p, cell)) return opaque = true, false;
                    if (context.step_after_hit) return k_hit = k + 1, false;   // at the object: stop walking (eq. 7)
                }
                return true;
            }, context.distance, t_walk, range.t_end);
        }
        if (k_hit < 0 || opaque) break;
        // Sample by sample, up to t_end (the samples beyond are skipped ones), until walk_again in a
        // row cannot show: the ray has left the object, and walks again from the next sample on.
        const int k_end = between.k_end;
        int k = k_hit, misses = 0;
        if (grid) {   // four at a time while four full steps are left; the same tests, in the same order
            const FourSamples<T> four(*grid, ray, steps.step_voxel);
            const int k_four_end = std::min(k_end, steps.steps.full_steps) - 3;   // k + 3 a full step
            auto cell_may_show = [&](int cell) { return context.voxel_cells->may_show(cell); };   // eq. 5
            while (k < k_four_end && misses < walk_again && !opaque) {
                int cells[4];
                alignas(16) float values[4];
                const unsigned may_show = four.at(k, cell_may_show, cells, values);
                if (may_show == 0) {                  // four misses (or as many as reach walk_again)
                    const int n = std::min(4, walk_again - misses);
                    misses += n, k += n;
                    continue;
                }
                opaque = !four.composite(*context.table, values, may_show, context.opaque_alpha, walk_again, in_front, k, misses, read);
            }
            if (opaque) break;
        }
        for (; k < k_end && misses < walk_again; ++k) {   // one at a time
            const glm::vec3 p = steps.position(k);
            const auto cell = cell_of(p);
            if (!context.voxel_cells->may_show(cell.index)) { ++misses; continue; }   // eq. 5, as above
            misses = 0;
            if (!add_sample(k, p, cell)) { opaque = true; break; }
        }
        if (opaque || k >= k_end) break;
        k_first = k;                            // the walk goes on from sample k, t_k = (k + 1/2) step:
        t_walk = float(k) * context.step_mm;    // half a step before it, clear of rounding
    }
    samples = read;
    return in_front;
}
// [/quote:skipping_loop]

// ---- maximum intensity projection over the cells that can raise it (docs/06, eq. 2, 8) -----------
// The pixel is the grey of the largest value, clamped to the window: a cell whose largest value
// is no more than the maximum so far, or than the window's black, cannot change it; once the
// maximum reaches the window's white, nothing can.  That holds for the macro cells the walk skips
// (eq. 2) and for each sample's voxel cell, whose largest voxel is kept as a byte, its level in
// the window (CellMaxLevels, common/cell_max.h; eq. 8).  With ray bounds (eq. 6) the ray goes
// sample by sample between them, testing each voxel cell, four samples at a time (eq. 8'): no walk.
// Either way the samples that can raise the maximum are taken, in order, so the image is the same.
template <class Sample, class CellOf, class T>
[[gnu::flatten]] float cast_max(const RayContext& context, const VoxelRay& ray, WalkRange range, Sample&& sample,
                                CellOf&& cell_of, const VoxelGrid<T>* grid, int& samples) {
    float max_value = -INFINITY;
    int k_max = -1;                             // the first sample that reached max_value
    int read = 0;                               // samples read
    const MarchSamples steps(ray, context.step_mm);
    const CellMaxLevels* levels = context.cell_levels;   // or none (--skip off)
    int beaten_level = levels ? levels->below(context.window.lo) : -1;   // voxel cells up to this level cannot beat max_value
    bool white = false;                         // the maximum has reached white: the pixel is final
    // [quote:mip_loop] MIP: each voxel cell against the maximum so far (eq. 8), sample by sample between the bounds (eq. 8')
    auto may_beat = [&](std::ptrdiff_t cell) { return !levels || levels->level(cell) > beaten_level; };   // eq. 8
    auto take_value = [&](int k, float value) {   // sample k, read: a new maximum?
        ++read;
        if (!(value > max_value)) return;
        max_value = value, k_max = k;
        if (levels) beaten_level = levels->below(std::max(max_value, context.window.lo));
        white = context.skip && max_value >= context.window.hi;
    };
    auto take_sample = [&](int k) {
        const glm::vec3 p = steps.position(k);
        const auto cell = cell_of(p);
        if (may_beat(cell.index)) take_value(k, sample(p, cell));
    };
    if (context.step_from_bounds && levels && std::isfinite(range.t_end)) {
        // Sample by sample from where the ray's bounds begin to where they end, as composite does (eq. 7').
        auto [k, k_end] = range.samples(context.step_mm, steps.count);
        if (grid) {   // four at a time while four full steps are left; the same tests, in the same order
            const FourSamples<T> four(*grid, ray, steps.step_voxel);
            for (const int k_four_end = std::min(k_end, steps.steps.full_steps) - 3; k < k_four_end && !white; k += 4) {
                int cells[4];
                alignas(16) float values[4];
                if (four.at(k, may_beat, cells, values) == 0) continue;   // none can beat the maximum: no voxel read
                for (int lane = 0; lane < 4 && !white; ++lane)   // in order: the maximum may rise in between
                    if (may_beat(cells[lane])) take_value(k + lane, values[lane]);
            }
        }
        for (; k < k_end && !white; ++k) take_sample(k);
        // [/quote:mip_loop]
    } else {   // walk the macro cells, skipping those that cannot beat the maximum (eq. 2)
        const std::vector<float>& cell_max = context.cells->value_max;
        march_skipping(*context.cells, steps, [&](std::size_t cell) {
            return context.skip && rounded_up(cell_max[cell]) <= std::max(max_value, context.window.lo);
        }, [&](int k_begin, int k_end) {
            for (int k = k_begin; k < k_end && !white; ++k) take_sample(k);
            return !white;
        }, context.distance, range.t_begin, range.t_end);
    }
    // [quote:refine_peak] the peak between two samples (docs/06, eq. 4)
    // The ray's true maximum lies up to half a step from its brightest sample.  Two more samples, a
    // quarter step before and after it, put one sample within an eighth of a step of the peak.
    // Only inside the window: at or beyond white, or at or below black, the grey is clamped.
    if (context.refine_peak && k_max >= 0 && context.window.lo < max_value && max_value < context.window.hi) {
        const glm::vec3 quarter_step = (0.25f * steps.length_mm(k_max)) * ray.direction_voxel;
        auto sample_at = [&](glm::vec3 p) { return sample(p, cell_of(p)); };
        max_value = std::max({max_value, sample_at(steps.position(k_max) - quarter_step),
                              sample_at(steps.position(k_max) + quarter_step)});
        read += 2;
    }
    // [/quote:refine_peak]
    samples = read;
    return max_value;
}

// ---- tiles (docs/06, "Tiles") ---------------------------------------------------------------------
// Threads take the next free tile of tile x tile pixels from a shared counter: the rays of a tile
// are close together in the volume, so they reuse the voxels each other brought into the cache.
// Taking a tile costs the threads a trip of the counter's cache line between the cores, so tiles
// are not small: 8 x 8 (4096 a frame) measured about 7 % slower than 32 x 32 on 2 threads.
// Each pixel is computed by one thread from the same inputs: the image is the same for any count.
template <class PixelFunction>
void parallel_tiles(int width, int height, int tile, int threads, PixelFunction&& render_pixel) {
    const int tiles_x = (width + tile - 1) / tile, tiles = tiles_x * ((height + tile - 1) / tile);
    parallel_rows(tiles, threads, [&](int t) {   // "rows" of the tile list: one tile per task
        const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
        for (int y = y0; y < std::min(y0 + tile, height); ++y)
            for (int x = x0; x < std::min(x0 + tile, width); ++x) render_pixel(x, y);
    });
}


int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 06: chapter 04's image, faster: empty-space skipping, early termination, tiles.",
                 "ch06_making_it_fast"};
    add_common_options(app, settings.common, "ch06_making_it_fast");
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
    app.add_option("--ert", settings.ert_epsilon,
                   "early ray termination: stop a ray once its opacity reaches 1 - EPS; the pixel then "
                   "differs by at most EPS times the brightest colour (default 1/512: below half an "
                   "8-bit level); 0: never stop early")
        ->check(number_in(0.0, 1.0))->capture_default_str();

    app.add_option("--skip", settings.skip, "empty-space skipping (the image is the same): leap: cells, and "
                   "leaps across boxes of empty cells; cells: cell by cell; off: every sample")
        ->check(CLI::IsMember({"leap", "cells", "off"}))->capture_default_str();
    app.add_option("--ray-bounds", settings.ray_bounds, "on: each ray starts and stops where it can first and "
                   "last meet a cell to sample, from the cells' boxes drawn into the image (eq. 6; the image "
                   "is the same); off: every ray walks from where it enters the volume (as it always does with --skip off)")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--after-hit", settings.after_hit, "composite: after a ray's first sample that may show, samples: "
                   "go on sample by sample, testing each voxel cell, and walk again after " +
                   std::to_string(kWalkAgain) + " in a row that cannot show (eq. 7; the image is the same); "
                   "cells: keep walking the macro cells")
        ->check(CLI::IsMember({"samples", "cells"}))->capture_default_str();
    app.add_option("--approach", settings.approach, "with ray bounds (composite: and --after-hit samples): step: a ray goes "
                   "sample by sample from where its bounds begin to where they end, without walking (eq. 7', 8'; the "
                   "image is the same); walk: it walks the macro cells to its first sample that may show, as without "
                   "bounds (MIP: all the way)")
        ->check(CLI::IsMember({"step", "walk"}))->capture_default_str();
    app.add_option("--simd", settings.simd, std::string("--interp linear: on: sample by sample (composite: after a ray's first hit; "
                   "MIP: with --approach step), four samples at a time in SSE2's lanes (the image is the same") + (FourSamples<float>::available ? "" : "; not on this processor: one at a time") +
                   "); off: one at a time")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--cell", settings.cell_voxels, "macro cell side, voxels")->check(CLI::Range(1, 256))->capture_default_str();
    app.add_option("--tiles", settings.tiles, "on: threads take square tiles of --tile-pixels; off: rows (chapter 04)")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--tile-pixels", settings.tile_pixels, "tile side, pixels (docs/06, \"Tiles\": 8 measured slower)")
        ->check(CLI::Range(1, 8192))->capture_default_str();
    app.add_option("--window", settings.window,
                   "--ray max: LO,HI, the data values shown black and white (default: 0,2000 on int16 "
                   "data such as the CT; the volume's value range otherwise)");
    app.add_option("--refine-peak", settings.refine_peak,
                   "--ray max: on: two more samples a quarter step either side of each ray's brightest "
                   "one (the maximum between samples, docs/06 eq. 4); off: chapter 05's MIP bit for bit")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();

    return run_chapter(app, argc, argv, [&] {
        const CommonOptions& common = settings.common;

        // ---- the volume, the transfer function and the step ------------------------------------
        const Volume volume = open_volume(common.volume);
        const TransferFunction tf = load_transfer_function(resolve_tf(settings.tf, volume));
        const float step_mm = resolve_step_mm(common, volume);   // --step, or by --quality a share of the smallest spacing
        // Tabulated over the volume's values for this step: opacity corrected (docs/03, eq. 3), colour
        // premultiplied.  Samples never leave [value_min, value_max]: interpolation only averages.
        const TransferTable table(tf, step_mm, volume.value_min, volume.value_max, 4096, settings.opacity_correction);
        // The macro cells; which of them this table shows (docs/06, eq. 1), or, for MIP, which can
        // rise above black; and each cell's distance to the nearest of those, for leaping (eq. 3).
        const bool mip = settings.ray == "max";
        const MacroCells cells(volume, settings.cell_voxels);
        const std::vector<std::uint8_t> visible = visible_cells(cells, table);
        const GreyWindow window = resolve_grey_window(settings.window, volume);
        const std::vector<std::uint8_t> sampled = mip ? brighter_cells(cells, window.lo) : visible;
        const std::vector<std::uint8_t> distance = empty_distance(cells, sampled);
        // Inside the cells that are sampled, chapter 04's per-sample test of the voxel cell, as
        // one bit per cell for this table (common/cell_max.h; docs/06, eq. 5).
        const bool use_voxel_cells = !mip && settings.skip != "off";
        const VisibleCellBits voxel_cells = use_voxel_cells ? VisibleCellBits(volume, table.invisible_below) : VisibleCellBits();
        const bool use_cell_levels = mip && settings.skip != "off";
        const CellMaxLevels cell_levels = use_cell_levels ? CellMaxLevels(volume, window.lo, window.hi) : CellMaxLevels();
        // The border of the sampled cells, whose boxes each frame draws into the image (eq. 6).
        // Only where cells are skipped: the bounds say where skipped cells are.
        const bool use_ray_bounds = settings.ray_bounds == "on" && settings.skip != "off";
        const std::vector<glm::ivec3> border = use_ray_bounds ? border_cells(cells, sampled) : std::vector<glm::ivec3>();
        const RayContext context{step_mm, &table,
                                 settings.ert_epsilon > 0.0f ? 1.0f - settings.ert_epsilon : INFINITY,
                                 &cells, visible, settings.skip == "leap" ? &distance : nullptr,
                                 use_voxel_cells ? &voxel_cells : nullptr, use_cell_levels ? &cell_levels : nullptr,
                                 use_voxel_cells && settings.after_hit == "samples",
                                 (mip || (use_voxel_cells && settings.after_hit == "samples")) && use_ray_bounds && settings.approach == "step",
                                 settings.skip != "off", window, settings.refine_peak == "on"};

        // ---- the camera -----------------------------------------------------------------------
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(),
                                           common.azimuth_deg, common.elevation_deg, common.fov_deg,
                                           common.width, common.height, common.distance_scale);
        const int threads = resolve_threads(common);

        // ---- one ray per pixel, tile by tile, skipping what cannot show (docs/06) -------------
        // The loop is compiled once per voxel type and reconstruction (visit_voxels), so the
        // per-sample code has no switch and no virtual call.
        Image image(common.width, common.height);
        RayBounds bounds;                                        // per pixel: where to walk (eq. 6)
        std::vector<std::uint32_t> samples_per_pixel(image.rgba.size());
        auto render_with = [&](auto&& sample, auto&& cell_of, const auto* grid) {   // grid: four at a time, or none
            auto render_pixel = [&](int x, int y) {
                const std::size_t i = std::size_t(y) * std::size_t(common.width) + std::size_t(x);
                if (use_ray_bounds && !mip && bounds.misses(x, y)) {   // no cell to sample on this ray: background
                    image.at(x, y) = glm::vec4(0.0f);
                    samples_per_pixel[i] = 0;
                    return;
                }
                const Ray world_ray = camera.ray_through_pixel(x, y);
                const VoxelRay ray = voxel_ray(volume, world_ray);   // entry, direction, length
                const WalkRange range = use_ray_bounds ? bounds.walk_range(x, y, ray.t_near_mm) : WalkRange{};
                glm::vec4 pixel(0.0f);                               // background: black
                int samples = 0;
                if (ray.hit && mip) {
                    const float value = cast_max(context, ray, range, sample, cell_of, grid, samples);
                    if (ray.length_mm > 0.0f) pixel = glm::vec4(glm::vec3(window.grey(value)), 1.0f);   // has steps
                } else if (ray.hit) {
                    pixel = cast_ray(context, ray, range, sample, cell_of, grid, samples);
                }
                image.at(x, y) = pixel;
                samples_per_pixel[i] = std::uint32_t(samples);
            };
            if (settings.tiles == "on")
                parallel_tiles(common.width, common.height, settings.tile_pixels, threads, render_pixel);
            else
                parallel_rows(common.height, threads, [&](int y) {
                    for (int x = 0; x < common.width; ++x) render_pixel(x, y);
                });
        };
        auto render = [&] {
            if (use_ray_bounds) draw_ray_bounds(camera, volume, cells, border, threads, bounds);   // eq. 6, per frame
            visit_voxels(volume, [&](const auto* voxels) {
                const VoxelGrid grid(volume, voxels);
                auto cell_of = [&](glm::vec3 p) { return grid.cell_in_box(p); };   // the voxel cell
                const bool four_at_a_time = settings.simd == "on" && FourSamples<float>::available && (context.step_after_hit || mip) &&
                                            volume.voxel_count() <= std::size_t(INT32_MAX);   // its lanes' indices are 32-bit
                if (settings.interpolation == "linear")
                    render_with([&](glm::vec3 p, auto cell) { return grid.linear_in_cell(p, cell); }, cell_of,
                                four_at_a_time ? &grid : nullptr);
                else
                    render_with([&](glm::vec3 p, auto) { return grid.nearest(p); }, cell_of, decltype(&grid)(nullptr));
            });
        };

        const auto t0 = std::chrono::steady_clock::now();
        FrameStats stats;
        if (common.frames > 0) stats = time_frames(common.frames, render);
        else render();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::uint64_t samples = 0, samples_without_ert = 0;   // and what chapter 04's march would visit
        for (std::uint32_t s : samples_per_pixel) samples += s;
        for (int y = 0; y < common.height; ++y)
            for (int x = 0; x < common.width; ++x) {
                const VoxelRay ray = voxel_ray(volume, camera.ray_through_pixel(x, y));
                const RaySteps steps = ray_steps(ray.hit ? ray.length_mm : 0.0f, step_mm);   // full ones and the residual
                samples_without_ert += std::uint64_t(steps.full_steps) + (steps.residual_mm > 0.0f ? 1u : 0u);
            }
        const double ert_speedup = samples > 0 ? double(samples_without_ert) / double(samples) : 1.0;

        // ---- write the image ------------------------------------------------------------------
        write_image(image, common.out);
        if (common.frames > 0) {
            const double ms_per_frame = stats.median_ms > 0.0 ? stats.median_ms : 1e-9;
            std::printf("%s\n", frames_json("06_making_it_fast", common.width, common.height, step_mm, threads,
                                            stats, samples,
                                            {{"tf", json_string(tf.name)},
                                             {"interp", json_string(settings.interpolation)},
                                             {"opacity_correction", settings.opacity_correction ? "true" : "false"},
                                             {"ert_epsilon", std::to_string(settings.ert_epsilon)},
                                             {"ray", json_string(settings.ray)},
                                             {"skip", json_string(settings.skip)},
                                             {"cell_voxels", std::to_string(settings.cell_voxels)},
                                             {"tiles", json_string(settings.tiles)},
                                             {"simd", json_string(settings.simd)},
                                             {"refine_peak", json_string(settings.refine_peak)},
                                             {"samples_without_ert", std::to_string(samples_without_ert)},
                                             {"ert_sample_ratio", std::to_string(ert_speedup)},
                                             {"msamples_per_s", std::to_string(1e-3 * double(samples) / ms_per_frame)}})
                                    .c_str());
        } else {
            std::printf("ch06: %s, %d x %d rays, step %.4g mm, --ray %s --tf %s --interp %s%s --ert %g --skip %s "
                        "--cell %d --tiles %s --simd %s: %llu samples (%llu steps: %.2fx fewer), %.1f ms -> %s\n",
                        volume.name.c_str(), common.width, common.height, step_mm, settings.ray.c_str(), tf.name.c_str(),
                        settings.interpolation.c_str(), settings.opacity_correction ? "" : " --no-opacity-correction",
                        settings.ert_epsilon, settings.skip.c_str(), settings.cell_voxels, settings.tiles.c_str(), settings.simd.c_str(),
                        (unsigned long long)samples, (unsigned long long)samples_without_ert,
                        ert_speedup, ms, common.out.c_str());
        }
        return 0;
    });
}
