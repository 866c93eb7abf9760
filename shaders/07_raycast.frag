#version 330 core
// Chapter 07, the GPU raycaster (docs/07_gpu_raycaster.md): chapter 04's front-to-back loop
// (and chapter 02's MIP), one fragment per pixel, with the same names as the C++.
//
// Compiled in variants by #defines that the program inserts after the #version line:
//   RAY_COMPOSITE or RAY_MAX              the ray function (--ray composite | max)
//   INTERP_LINEAR or INTERP_NEAREST       reconstruction (--interp linear | nearest)
//   JITTER                                chapter 05's per-pixel sample offset (--jitter on)
//   SHADE                                 chapter 05's headlight Blinn-Phong (--shade, composite)
//   PREINTEGRATE                          chapter 05's pre-integrated segments (--preintegrate, composite)
// Spaces: the camera frame is in world mm; marching is in voxel coordinates (voxel (i,j,k)'s
// centre at p = (i,j,k), the box [0, dims - 1]); t and lengths are in mm along the ray.

// ---- inputs (chapters/07_gpu_raycaster/main.cpp, set_uniforms) -------------------------------
uniform sampler3D volume_texture;    // texel values; value = texel * value_scale + value_offset
uniform sampler1D transfer_texture;  // TransferTable::rgba: premultiplied (alpha_s c, alpha_s) per step
uniform sampler3D cell_texture;      // per macro cell: visible 1 / 0 (composite), largest value (MIP)
uniform bool use_ray_bounds;         // walk only between the pixel's ray bounds (--ray-bounds on)
uniform sampler2D ray_bounds_texture; // per pixel (-t_first, t_last), mm from the eye (07_ray_bounds.frag)
uniform ivec3 dims;                  // voxels along x, y, z
uniform vec3 texel_size;             // 1 / dims: one texel in texture coordinates
uniform vec3 spacing_mm;             // between voxel centres, mm
uniform ivec3 cell_dims;             // macro cells along x, y, z (common/macro_cells.h)
uniform float cell_voxels;           // B: voxels along a cell's side
uniform vec3 eye_voxel;              // the camera position, voxel coordinates
uniform vec3 forward;                // camera frame, world, unit vectors (common/camera.h)
uniform vec3 right;
uniform vec3 up;
uniform float tan_half_fov;          // tan(vertical fov / 2)
uniform float aspect;                // width / height
uniform vec2 image_size;             // pixels
uniform float step_mm;               // the full ray step, mm
uniform float ert_epsilon;           // stop when A >= 1 - ert_epsilon (composite)
uniform float value_scale;           // texel -> volume value (e.g. HU)
uniform float value_offset;
uniform float table_value_lo;        // TransferTable::value_lo
uniform float table_index_scale;     // (N - 1) / (value_hi - value_lo)
uniform float table_entries;         // N
uniform float window_lo;             // MIP grey window: the value shown black ...
uniform float window_hi;             // ... and the value shown white
// SHADE: ShadingSettings (common/shading.h), the same names and values as chapter 05's.
uniform float ambient;               // share of colour lit by no light
uniform float diffuse;               // Lambert share
uniform float specular;              // white highlight strength
uniform float shininess;             // Phong exponent
uniform float gradient_floor_per_mm; // below this |gradient| (value units / mm): unshaded
// PREINTEGRATE: PreIntegrationTable (common/preintegration.h) as an N x N RGBA32F texture,
// texel (front, back) = rgba[front + N back], read by texelFetch only (no filtering).
uniform sampler2D preintegration_texture;
uniform int preintegration_entries;          // N
uniform float preintegration_value_lo;       // PreIntegrationTable::value_lo
uniform float preintegration_index_scale;    // (N - 1) / (value_hi - value_lo)

layout(location = 0) out vec4 colour;         // premultiplied RGBA; black, transparent background
layout(location = 1) out float sample_count;  // samples this ray took (--frames' "samples")

// ---- reading the volume (common/sampler.h) ---------------------------------------------------
// [quote:gpu_sample] reading the volume and the transfer function: two texture reads
// The texel value at voxel position p_voxel; the caller maps it to the volume's units.
float sample_volume(vec3 p_voxel) {
#ifdef INTERP_NEAREST
    // VoxelGrid::nearest: the closest voxel centre, p clamped to the box.
    ivec3 voxel = ivec3(clamp(p_voxel, vec3(0.0), vec3(dims - 1)) + 0.5);
    return texelFetch(volume_texture, voxel, 0).r;
#else
    // VoxelGrid::linear: trilinear between the eight voxel centres around p, by the texture unit.
    // [exercise:texel_centre] the texture coordinate of voxel position p_voxel (docs/07, eq. 1)
    // Texel i's centre is at (i + 0.5) / dims (docs/07, "Texel centres"); CLAMP_TO_EDGE clamps
    // p to the box as the C++ does.
    return textureLod(volume_texture, (p_voxel + 0.5) * texel_size, 0.0).r;
    // [/exercise:texel_centre] stub: return textureLod(volume_texture, p_voxel * texel_size, 0.0).r;
#endif
}

// TransferTable::lookup (common/transfer_function.h): entry i holds the value
// table_value_lo + i / table_index_scale; the 1D texture's texel i is centred at (i + 0.5) / N.
vec4 lookup(float value) {
    float u = (value - table_value_lo) * table_index_scale;   // fractional entry index
    return textureLod(transfer_texture, (u + 0.5) / table_entries, 0.0);
}
// [/quote:gpu_sample]

// The volume's value (e.g. HU) at voxel position p_voxel.
float value_at(vec3 p_voxel) { return sample_volume(p_voxel) * value_scale + value_offset; }

// ---- chapter 05's jitter (common/jitter.h, docs/05, eq. 1) ----------------------------------
// [quote:gpu_jitter] pcg_hash and pixel_jitter in uint arithmetic: the CPU's offsets, bit for bit
// PCG hash (Jarzynski and Olano 2020): GLSL's uint wraps modulo 2^32 as C++'s std::uint32_t does.
uint pcg_hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// The offset of pixel (x, y), row y counted from the top: the top 24 bits, exact in a float.
float pixel_jitter(int x, int y, uint seed) {
    uint h = pcg_hash(uint(x) + pcg_hash(uint(y) + pcg_hash(seed)));
    return float(h >> 8u) * (1.0 / 16777216.0);
}
// [/quote:gpu_jitter]

// ---- chapter 05's shading (common/shading.h, docs/05, eq. 2-4) ------------------------------
// [quote:gpu_shading] central differences on the texture, gated Blinn-Phong with a headlight
// gradient_per_mm: central differences one voxel apart, one-sided at the border (docs/05, eq. 2).
vec3 gradient_per_mm(vec3 p) {
    vec3 g = vec3(0.0);
    for (int axis = 0; axis < 3; ++axis) {
        vec3 lo = p, hi = p;
        hi[axis] = min(p[axis] + 1.0, float(dims[axis] - 1));
        lo[axis] = max(p[axis] - 1.0, 0.0);
        float span_voxels = hi[axis] - lo[axis];
        if (span_voxels > 0.0) g[axis] = (value_at(hi) - value_at(lo)) / (span_voxels * spacing_mm[axis]);
    }
    return g;
}

// shade_headlight: colour rgb (not premultiplied) lit along view_direction (docs/05, eq. 4),
// blended in between one and two gradient floors, unshaded below.
vec3 shade_headlight(vec3 rgb, vec3 g, vec3 view_direction) {
    float gradient_length = length(g);
    float weight = gradient_floor_per_mm > 0.0
                       ? clamp((gradient_length - gradient_floor_per_mm) / gradient_floor_per_mm, 0.0, 1.0)
                       : (gradient_length > 0.0 ? 1.0 : 0.0);
    if (!(weight > 0.0)) return rgb;                                   // also catches a NaN length
    vec3 normal = g / gradient_length;
    float n_dot_l = abs(dot(normal, view_direction));                  // headlight: l = h = -view
    vec3 lit = min(rgb * (ambient + diffuse * n_dot_l) + vec3(specular * pow(n_dot_l, shininess)), vec3(1.0));
    return rgb + weight * (lit - rgb);
}

// A classified sample (alpha c, alpha) at p_voxel, lit when --shade (else as it is).
vec4 shade(vec4 sample_rgba, vec3 p_voxel, vec3 view_direction) {
#ifdef SHADE
    if (!(sample_rgba.a > 0.0)) return sample_rgba;
    vec3 c = shade_headlight(sample_rgba.rgb / sample_rgba.a, gradient_per_mm(p_voxel), view_direction);
    return vec4(c * sample_rgba.a, sample_rgba.a);
#else
    return sample_rgba;
#endif
}
// [/quote:gpu_shading]

// ---- chapter 05's pre-integrated table (PreIntegrationTable::lookup, docs/05, eq. 5-6) -------
// [quote:gpu_preintegration_lookup] the segment (s_front, s_back): bilinear by hand on texelFetch, as the C++
vec4 lookup_segment(float s_front, float s_back, float length_mm) {
    int entries = preintegration_entries;
    float last = float(entries - 1);
    float uf = clamp((s_front - preintegration_value_lo) * preintegration_index_scale, 0.0, last);
    float ub = clamp((s_back - preintegration_value_lo) * preintegration_index_scale, 0.0, last);
    int f0 = min(int(uf), entries - 2), b0 = min(int(ub), entries - 2);
    float wf = uf - float(f0), wb = ub - float(b0);
    vec4 row0_0 = texelFetch(preintegration_texture, ivec2(f0, b0), 0);
    vec4 row0_1 = texelFetch(preintegration_texture, ivec2(f0 + 1, b0), 0);
    vec4 row1_0 = texelFetch(preintegration_texture, ivec2(f0, b0 + 1), 0);
    vec4 row1_1 = texelFetch(preintegration_texture, ivec2(f0 + 1, b0 + 1), 0);
    vec4 near_back = row0_0 + wf * (row0_1 - row0_0);
    vec4 far_back = row1_0 + wf * (row1_1 - row1_0);
    vec4 full = near_back + wb * (far_back - near_back);
    // A segment of another length: alpha' = 1 - (1 - alpha)^(length / d), colour scaled with it.
    if (length_mm == step_mm || !(full.a > 0.0)) return full;
    float alpha = 1.0 - pow(1.0 - full.a, length_mm / step_mm);
    return vec4(full.rgb * (alpha / full.a), alpha);
}
// [/quote:gpu_preintegration_lookup]

// ---- the DDA's step into the next macro cell (CellWalk::walk, common/macro_cells.h) ----------
// The axes whose face the ray crosses first move on (two or three at an edge or a corner).
// Rounding may carry the DDA out of the grid just before the ray ends: it then stays in the last
// cell, and that axis is not crossed again.
void next_cell(float t_exit, ivec3 cell_step, vec3 t_delta, inout ivec3 cell, inout vec3 t_next) {
    bvec3 crossing = equal(t_next, vec3(t_exit));
    ivec3 moved = cell + ivec3(crossing) * cell_step;
    bvec3 outside = bvec3(ivec3(lessThan(moved, ivec3(0))) + ivec3(greaterThanEqual(moved, cell_dims)));
    cell = clamp(moved, ivec3(0), cell_dims - 1);
    t_next = mix(t_next + vec3(crossing) * t_delta, vec3(3.0e38), outside);
}

void main() {
    colour = vec4(0.0);
    sample_count = 0.0;
    // Each step's sample at fraction `offset` of it: 0.5, chapter 04's midpoints, or the pixel's
    // jitter (docs/05, eq. 1), the pixel's row counted from the top as the C++ counts it.
    float offset = 0.5;
#ifdef JITTER
    offset = pixel_jitter(int(gl_FragCoord.x), int(image_size.y) - 1 - int(gl_FragCoord.y), 0u);
#endif

    // [quote:gpu_ray] the pixel's ray, into voxel coordinates, the slab test, the steps
    // ---- the camera ray through this pixel's centre (Camera::ray_through_pixel) ---------------
    // gl_FragCoord is (x + 0.5, y + 0.5) with y counted up from the bottom row, so the C++'s
    // 1 - 2 (row + 0.5) / height, row counted from the top, is 2 gl_FragCoord.y / height - 1.
    float sx = (2.0 * gl_FragCoord.x / image_size.x - 1.0) * tan_half_fov * aspect;
    float sy = (2.0 * gl_FragCoord.y / image_size.y - 1.0) * tan_half_fov;
    vec3 direction = normalize(forward + sx * right + sy * up);

    // ---- into voxel coordinates, and the slab test there (voxel_ray, intersect_ray_box) -------
    // t stays in mm: origin and direction are both divided by the spacing.
    vec3 origin_voxel = eye_voxel;
    vec3 direction_voxel = direction / spacing_mm;
    vec3 box_min = vec3(0.0);
    vec3 box_max = vec3(dims - 1);
    float t_near = 0.0;                               // only t >= 0 counts
    float t_far = 3.0e38;
    for (int axis = 0; axis < 3; ++axis) {
        if (direction_voxel[axis] == 0.0) {           // parallel: decided by comparison, never 0 * inf
            if (origin_voxel[axis] < box_min[axis] || origin_voxel[axis] > box_max[axis]) return;
            continue;                                 // inside this slab for every t
        }
        // Update the interval for this axis's slab (docs/01, eq. 1-2).
        float inv_direction = 1.0 / direction_voxel[axis];
        float t_enter = (box_min[axis] - origin_voxel[axis]) * inv_direction;
        float t_leave = (box_max[axis] - origin_voxel[axis]) * inv_direction;
        if (t_enter > t_leave) { float swap = t_enter; t_enter = t_leave; t_leave = swap; }
        t_leave *= 1.0000003576;                      // 1 + 2 gamma(3): conservative against rounding
        t_near = t_enter > t_near ? t_enter : t_near;
        t_far = t_leave < t_far ? t_leave : t_far;
        if (t_near > t_far) return;                   // a miss: the background
    }
    vec3 entry_voxel = origin_voxel + t_near * direction_voxel;
    float length_mm = t_far - t_near;

    // ---- the steps: full steps, then the residual (ray_steps, march; common/ray_march.h) ------
    int full_steps = int(floor(length_mm / step_mm));
    float residual_mm = length_mm - float(full_steps) * step_mm;
    if (residual_mm < 0.0) residual_mm = 0.0;                       // rounding of the floor
    if (residual_mm >= step_mm) { ++full_steps; residual_mm -= step_mm; }
    vec3 step_voxel = step_mm * direction_voxel;                    // one full step, voxels
    vec3 residual_voxel = entry_voxel + (float(full_steps) * step_mm + offset * residual_mm) * direction_voxel;
    // [/quote:gpu_ray]

    // ---- the macro cells along the ray: a 3D DDA (CellWalk::walk, common/macro_cells.h) --------
    // Cell c spans [c B, (c + 1) B) voxels on each axis.  t_next: where the ray crosses the next
    // cell face on each axis (mm from the entry point); t_delta: the t across one cell.  A zero
    // direction component becomes a tiny positive one: that axis's faces are never crossed.
    vec3 inv_direction_voxel = 1.0 / mix(direction_voxel, vec3(1.0e-30), equal(direction_voxel, vec3(0.0)));
    ivec3 cell = clamp(ivec3(floor(entry_voxel / cell_voxels)), ivec3(0), cell_dims - 1);
    ivec3 cell_step = ivec3(sign(direction_voxel));
    vec3 next_faces = (vec3(cell) + vec3(greaterThan(direction_voxel, vec3(0.0)))) * cell_voxels;
    vec3 t_next = (next_faces - entry_voxel) * inv_direction_voxel;
    vec3 t_delta = cell_voxels * abs(inv_direction_voxel);
    float steps_per_mm = 1.0 / step_mm;
    int samples = 0;
    int k = 0;                                        // the next full step to take (or skip)
    int k_stop = full_steps;                          // the walk ends before step k_stop

    // ---- ray bounds: where this ray can meet a cell it samples (docs/07, "Where each ray starts
    // and stops"; docs/06, eq. 6).  Samples outside [t_first, t_last] lie in skipped cells: start
    // at the last sample before t_first and stop after the first one past t_last, and the walk
    // starts half a step before sample k, clear of rounding.  No cell at all: no full step.
    if (use_ray_bounds) {
        vec2 bounds = texelFetch(ray_bounds_texture, ivec2(gl_FragCoord.xy), 0).rg;
        float walk_begin = -bounds.x - t_near;        // t_first and t_last as t from the entry
        float walk_end = bounds.y - t_near;
        k = int(clamp(floor(walk_begin * steps_per_mm - offset), 0.0, float(full_steps)));
        k_stop = int(clamp(floor(walk_end * steps_per_mm - offset) + 2.0, float(k), float(full_steps)));
        if (k > 0 && k < k_stop) {
            vec3 walk_voxel = entry_voxel + (float(k) + offset - 0.5) * step_voxel;
            cell = clamp(ivec3(floor(walk_voxel / cell_voxels)), ivec3(0), cell_dims - 1);
            next_faces = (vec3(cell) + vec3(greaterThan(direction_voxel, vec3(0.0)))) * cell_voxels;
            t_next = (next_faces - entry_voxel) * inv_direction_voxel;
        }
    }

#ifdef RAY_MAX
    // ---- maximum intensity projection (chapter 02, --ray max) --------------------------------
    // A cell no brighter than the maximum so far (or than the window's black) cannot change the
    // pixel: skip it (docs/06, eq. 2).  Once the maximum reaches the window's white, stop.
    float max_texel = -3.0e38;                                     // largest texel value so far
    float max_value = -3.0e38;                                     // the same in the volume's units
    while (k < k_stop) {
        float t_exit = min(min(t_next.x, t_next.y), t_next.z);    // where the ray leaves this cell
        int k_end = int(clamp(ceil(t_exit * steps_per_mm - offset), float(k), float(full_steps)));
        if (texelFetch(cell_texture, cell, 0).r > max(max_value, window_lo)) {   // else: skip it
            for (; k < k_end; ++k, ++samples)
                max_texel = max(max_texel, sample_volume(entry_voxel + (float(k) + offset) * step_voxel));
            max_value = max_texel * value_scale + value_offset;    // the map increases: max commutes
            if (max_value >= window_hi) break;                     // white: the pixel is final
        }
        k = k_end;
        next_cell(t_exit, cell_step, t_delta, cell, t_next);
    }
    if (max_value < window_hi && residual_mm > 0.0) {
        max_texel = max(max_texel, sample_volume(residual_voxel));
        max_value = max_texel * value_scale + value_offset;
        ++samples;
    }
    if (full_steps == 0 && residual_mm == 0.0) return;             // grazing ray: no sample
    float grey = clamp((max_value - window_lo) / (window_hi - window_lo), 0.0, 1.0);
    colour = vec4(vec3(grey), 1.0);
    sample_count = float(samples);
#elif defined(PREINTEGRATE)
    // [quote:gpu_preintegrated_loop] pre-integration: the segments between samples (march_segments), no skipping
    // ---- chapter 05's pre-integrated compositing (docs/05, eq. 5-6; common/preintegration.h) ----
    // Segment boundaries at the entry, at every sample entry + (k + offset) step and at the exit;
    // each segment looked up by the values at its two ends.  Every end value is needed: no cell is
    // skipped.  Between two samples a segment is exactly step_mm; the first and last are shorter.
    float s_front = value_at(entry_voxel);
    float t_previous = 0.0;
    bool terminated = false;
    for (int k = 0; !terminated; ++k) {
        float t = (float(k) + offset) * step_mm;                   // computed, not accumulated
        if (t >= length_mm) break;
        if (t > t_previous) {
            vec3 p_voxel = entry_voxel + (float(k) + offset) * step_voxel;   // the segment's back end
            float s_back = value_at(p_voxel);
            vec4 segment_rgba = lookup_segment(s_front, s_back, k == 0 ? t : step_mm);
            colour += (1.0 - colour.a) * shade(segment_rgba, p_voxel, direction);   // "under" (docs/04, eq. 2)
            s_front = s_back;
            t_previous = t;
            ++samples;
            terminated = colour.a >= 1.0 - ert_epsilon;            // early ray termination
        }
    }
    if (!terminated && length_mm > t_previous) {                   // the last segment, to the exit
        vec3 exit_voxel = entry_voxel + length_mm * direction_voxel;
        vec4 segment_rgba = lookup_segment(s_front, value_at(exit_voxel), length_mm - t_previous);
        colour += (1.0 - colour.a) * shade(segment_rgba, exit_voxel, direction);
        ++samples;
    }
    // [/quote:gpu_preintegrated_loop]
    sample_count = float(samples);
#else
    // [quote:gpu_composite] front to back over the visible cells, until nearly opaque; the residual step
    // ---- front-to-back compositing with early ray termination (chapter 04) ---------------------
    // A cell where the table is zero for every value it holds adds exactly nothing: skip it
    // (docs/06, eq. 1).
    bool terminated = false;
    while (k < k_stop && !terminated) {
        float t_exit = min(min(t_next.x, t_next.y), t_next.z);    // where the ray leaves this cell
        int k_end = int(clamp(ceil(t_exit * steps_per_mm - offset), float(k), float(full_steps)));
        if (texelFetch(cell_texture, cell, 0).r != 0.0) {          // else: invisible, skip it
            for (; k < k_end; ++k) {
                ++samples;
                // [exercise:front_to_back] sample k at k + offset steps (0.5 without --jitter), classify and shade() it, "under", stop once nearly opaque
                vec3 p_voxel = entry_voxel + (float(k) + offset) * step_voxel;   // offset 0.5: the midpoint
                float value = sample_volume(p_voxel) * value_scale + value_offset;
                vec4 sample_rgba = shade(lookup(value), p_voxel, direction);   // (alpha_s c, alpha_s), --shade: lit
                colour += (1.0 - colour.a) * sample_rgba;          // "under" (docs/04, eq. 2)
                if (colour.a >= 1.0 - ert_epsilon) { terminated = true; break; }   // early ray termination
                // [/exercise:front_to_back]
            }
        }
        k = terminated ? k : k_end;
        next_cell(t_exit, cell_step, t_delta, cell, t_next);
    }
    if (!terminated && residual_mm > 0.0) {
        // The residual step: its own opacity 1 - (1 - alpha_s)^(residual / step) (docs/03, eq. 3),
        // the colour scaled with it (the table's colour is premultiplied by alpha_s).
        vec4 sample_rgba = lookup(sample_volume(residual_voxel) * value_scale + value_offset);
        if (sample_rgba.a > 0.0) {
            float alpha_r = sample_rgba.a >= 1.0 ? 1.0 : 1.0 - pow(1.0 - sample_rgba.a, residual_mm / step_mm);
            sample_rgba *= alpha_r / sample_rgba.a;
        }
        colour += (1.0 - colour.a) * shade(sample_rgba, residual_voxel, direction);
        ++samples;
    }
    // [/quote:gpu_composite]
    sample_count = float(samples);
#endif
}
