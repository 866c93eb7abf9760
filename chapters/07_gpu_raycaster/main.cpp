// Chapter 07: the GPU raycaster (docs/07_gpu_raycaster.md).
//
// Chapter 04's front-to-back loop with early ray termination (and chapter 02's MIP), moved into
// a fragment shader: shaders/07_raycast.frag runs once per pixel of one full-screen triangle,
// finds its ray and the box, and marches through the volume held in a 3D texture, reading the
// transfer function from a 1D texture built from the same TransferTable as the CPU chapters.
// Headless by default (OSMesa, Mesa's llvmpipe); --window opens an interactive GLFW window.
// Chapter 05's three fixes are options here too, in GLSL with the same math (docs/07, "Chapter 05's
// options on the GPU"): --jitter on, --shade, --preintegrate.  Chapter 06's ray bounds are drawn
// the GPU's way, as the surface of the cells to sample (ray_bounds_pass.h; docs/07, "Where each ray
// starts and stops").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "camera.h"
#include "cli.h"
#include "frame_timer.h"
#include "gl_context.h"
#include "gl_program.h"
#include "grey_window.h"
#include "image.h"
#include "parallel_rows.h"
#include "preintegration.h"
#include "ray_bounds_pass.h"
#include "render_target.h"
#include "shading.h"
#include "transfer_function.h"
#include "volume_source.h"
#include "volume_texture.h"
#include "window.h"

// ---- settings -------------------------------------------------------------------------------
struct Settings {
    CommonOptions common;                  // --volume, --out, --width, ... (common/cli.h)
    std::string ray = "composite";         // composite (chapter 04) | max (chapter 02's MIP)
    std::string tf;                        // preset or .tf file; "" = chapter 04's choice
    float ert_epsilon = 1.0f / 512.0f;     // stop at A >= 1 - epsilon; 0: only once A = 1 (docs/04, eq. 5)
    std::string interpolation = "linear";  // linear (the texture unit) | nearest (texelFetch)
    std::string grey;                      // "LO,HI": MIP grey window, data units; "" = chapter 02's rule
    std::string texture_format = "auto";   // auto: R8 / R16 / R32F by voxel type | r32f
    std::string skip = "on";               // empty-space skipping by macro cells: on | off (same image)
    std::string ray_bounds = "on";         // on: walk each ray only between its ray bounds (same image)
    bool window = false;                   // open a GLFW window instead of rendering headless
    int window_frames = 0;                 // > 0: the window renders this many frames, saves, exits
    std::string jitter = "off";            // on: chapter 05's per-pixel sample offset (docs/05, eq. 1) | off
    bool shade = false;                    // --shade: chapter 05's headlight Blinn-Phong (docs/05, eq. 2-4)
    bool preintegrate = false;             // --preintegrate: chapter 05's 2D table (docs/05, eq. 5-6)
    float gradient_floor = 1e-3f;          // no shading below this |gradient|: value range per voxel (chapter 05's)
};

// The transfer function, chapter 04's rule: ct-bone on the CT (int16, HU), data/tf/phantom.tf
// (values in [0, 1]) on anything else.
std::string resolve_tf(const std::string& option, const Volume& volume) {
    if (!option.empty()) return option;
    return volume.type == VoxelType::int16 ? "ct-bone" : VR_TF_DIR "/phantom.tf";
}

// ---- what the shader reads besides the camera ------------------------------------------------
struct Scene {
    VolumeTexture volume;          // the 3D texture and how to map its texels to values
    TransferTable table;           // the transfer function for one step (common/transfer_function.h)
    GLuint transfer_texture = 0;   // the table as a 1D texture
    GLuint composite_cells = 0;    // macro-cell textures for skipping (volume_texture.h)
    GLuint mip_cells = 0;
    bool skip = true;              // false: the cell textures never skip
    SurfaceMesh composite_surface;    // the surface of the sampled cells, drawn for the ray bounds
    SurfaceMesh mip_surface;
    bool preintegrate = false;     // --preintegrate: that loop walks no cells, so takes no bounds
    GreyWindow grey{0.0f, 1.0f};   // MIP only
    float step_mm = 1.0f;          // the full ray step, mm
    float ert_epsilon = 0.0f;      // early ray termination threshold
    ShadingSettings shading;       // --shade: chapter 05's coefficients and gradient floor (common/shading.h)
    PreIntegrationTable preintegrated;     // --preintegrate: per (front, back) value pair, for step_mm
    GLuint preintegration_texture = 0;     // the same as an N x N 2D texture
};

// The surface of the cells a ray may sample, for the ray bounds to draw (ray_bounds_pass.h): for
// composite the visible cells, for MIP those brighter than the window's black, as the shader's
// two skip tests decide (docs/06, eq. 1-2), its faces merged into rectangles where they lie in one plane.
void upload_surface(const VolumeTexture& volume, const std::vector<std::uint8_t>& sampled, SurfaceMesh& mesh) {
    const std::vector<FaceRectangle> rectangles = merge_coplanar_faces(surface_faces(volume.cells, sampled), volume.cells.dims);
    upload_surface_mesh(rectangles, volume.cells, volume.dims, mesh);
}

// The table of chapter 04: over the volume's value range, opacity corrected for the step.
TransferTable make_table(const TransferFunction& tf, const Volume& volume, float step_mm) {
    return TransferTable(tf, step_mm, volume.value_min, volume.value_max);
}

// Chapter 05's pre-integrated table for this step, over the same values (docs/05, eq. 5-6).
PreIntegrationTable make_preintegrated(const TransferFunction& tf, const Volume& volume, float step_mm) {
    return PreIntegrationTable(tf, step_mm, volume.value_min, volume.value_max);
}

// The table as a GL_RGBA32F 2D texture, texel (front, back) = rgba[front + N back]: the shader
// reads it only by texelFetch and interpolates as the C++ does, so no filtering mode matters.
GLuint upload_preintegration_texture(const PreIntegrationTable& table, GLuint texture = 0) {
    if (texture == 0) glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, table.entries, table.entries, 0, GL_RGBA, GL_FLOAT, table.rgba.data());
    check_gl("uploading the pre-integration texture");
    return texture;
}

// Sets every uniform of shaders/07_raycast.frag from the C++ objects of the same names.
void set_uniforms(GLuint program, const Scene& scene, const Camera& camera) {
    auto location = [&](const char* name) { return glGetUniformLocation(program, name); };
    const VolumeTexture& volume = scene.volume;
    const glm::vec3 eye_voxel(camera.eye_mm / volume.spacing_mm);   // as voxel_ray does, in double
    glUniform1i(location("volume_texture"), 0);
    glUniform1i(location("transfer_texture"), 1);
    glUniform3i(location("dims"), volume.dims.x, volume.dims.y, volume.dims.z);
    const glm::vec3 texel_size = 1.0f / glm::vec3(volume.dims);
    glUniform3f(location("texel_size"), texel_size.x, texel_size.y, texel_size.z);
    glUniform3f(location("spacing_mm"), float(volume.spacing_mm.x), float(volume.spacing_mm.y), float(volume.spacing_mm.z));
    glUniform3f(location("eye_voxel"), eye_voxel.x, eye_voxel.y, eye_voxel.z);
    glUniform3f(location("forward"), float(camera.forward.x), float(camera.forward.y), float(camera.forward.z));
    glUniform3f(location("right"), float(camera.right.x), float(camera.right.y), float(camera.right.z));
    glUniform3f(location("up"), float(camera.up.x), float(camera.up.y), float(camera.up.z));
    glUniform1f(location("tan_half_fov"), float(camera.tan_half_fov));
    glUniform1f(location("aspect"), float(double(camera.width) / double(camera.height)));
    glUniform2f(location("image_size"), float(camera.width), float(camera.height));
    glUniform1f(location("step_mm"), scene.step_mm);
    glUniform1f(location("ert_epsilon"), scene.ert_epsilon);
    glUniform1f(location("value_scale"), volume.value_scale);
    glUniform1f(location("value_offset"), volume.value_offset);
    const int entries = int(scene.table.rgba.size());
    glUniform1f(location("table_value_lo"), scene.table.value_lo);
    glUniform1f(location("table_index_scale"), float(entries - 1) / (scene.table.value_hi - scene.table.value_lo));
    glUniform1f(location("table_entries"), float(entries));
    glUniform1f(location("window_lo"), scene.grey.lo);
    glUniform1f(location("window_hi"), scene.grey.hi);
    glUniform1i(location("cell_texture"), 2);
    glUniform3i(location("cell_dims"), volume.cells.dims.x, volume.cells.dims.y, volume.cells.dims.z);
    glUniform1f(location("cell_voxels"), float(volume.cells.cell_voxels));
    const ShadingSettings& shading = scene.shading;   // --shade (unused otherwise)
    glUniform1f(location("ambient"), shading.ambient);
    glUniform1f(location("diffuse"), shading.diffuse);
    glUniform1f(location("specular"), shading.specular);
    glUniform1f(location("shininess"), shading.shininess);
    glUniform1f(location("gradient_floor_per_mm"), shading.gradient_floor_per_mm);
    const PreIntegrationTable& preintegrated = scene.preintegrated;   // --preintegrate (unused otherwise)
    glUniform1i(location("preintegration_texture"), 3);
    glUniform1i(location("preintegration_entries"), preintegrated.entries);
    glUniform1f(location("preintegration_value_lo"), preintegrated.value_lo);
    glUniform1f(location("preintegration_index_scale"),   // as PreIntegrationTable computes it
                float(preintegrated.entries - 1) / (preintegrated.value_hi - preintegrated.value_lo));
}

// One frame: the ray bounds first, then every pixel of `target` runs the fragment shader once.
// The frame takes the bounds (and says so: the result) with --ray-bounds on (`bounds` given), a
// loop that walks cells (not composite --preintegrate) and a camera they hold for.
bool draw(GLuint program, bool mip, const Scene& scene, const Camera& camera, const RenderTarget& target,
          RayBoundsPass* bounds) {
    const float margin_voxels = ray_bounds_margin_voxels(camera, scene.volume);
    const bool use_ray_bounds = bounds && (mip || !scene.preintegrate) && ray_bounds_apply(camera, scene.volume, margin_voxels);
    if (use_ray_bounds) bounds->draw(mip ? scene.mip_surface : scene.composite_surface, scene.volume, camera, margin_voxels);
    target.bind();
    glUseProgram(program);
    set_uniforms(program, scene, camera);
    glUniform1i(glGetUniformLocation(program, "use_ray_bounds"), use_ray_bounds);
    glUniform1i(glGetUniformLocation(program, "ray_bounds_texture"), 4);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_3D, scene.volume.texture);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_1D, scene.transfer_texture);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_3D, mip ? scene.mip_cells : scene.composite_cells);
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_2D, scene.preintegration_texture);
    glActiveTexture(GL_TEXTURE4);
    glBindTexture(GL_TEXTURE_2D, use_ray_bounds ? bounds->texture() : 0);
    glDrawArrays(GL_TRIANGLES, 0, 3);   // the full-screen triangle (shaders/07_raycast.vert)
    return use_ray_bounds;
}

// The shader variant: ray function, reconstruction, and chapter 05's options (shading and
// pre-integration for composite only, as in chapter 05).
GLuint load_raycaster(const std::string& ray, const Settings& settings) {
    std::vector<std::string> defines = {ray == "max" ? "RAY_MAX" : "RAY_COMPOSITE",
                                        settings.interpolation == "nearest" ? "INTERP_NEAREST" : "INTERP_LINEAR"};
    if (settings.jitter == "on") defines.push_back("JITTER");
    if (settings.shade && ray != "max") defines.push_back("SHADE");
    if (settings.preintegrate && ray != "max") defines.push_back("PREINTEGRATE");
    return load_program("07_raycast.vert", "07_raycast.frag", defines);
}

// ---- the interactive window (docs/07, "The window") -------------------------------------------
// Drag: orbit; wheel: zoom; M / C: MIP / composite; + / -: step x 1.25 / / 1.25; T: next transfer
// function; S: screenshot to --out; Escape: quit.  --window-frames N: N frames, a screenshot, exit.
int run_window(AppWindow& window, Settings& settings, Scene& scene, const Volume& volume,
               const std::vector<std::string>& tf_names, RayBoundsPass* bounds) {
    CommonOptions& view = settings.common;
    const GLuint programs[2] = {load_raycaster("composite", settings), load_raycaster("max", settings)};
    bool mip = settings.ray == "max";
    std::size_t tf_index = 0;
    TransferFunction tf = load_transfer_function(tf_names[tf_index]);
    int width = 0, height = 0;
    window.framebuffer_size(width, height);
    RenderTarget target(width, height);
    auto save = [&] {
        write_image(target.read_image(), view.out);
        std::printf("ch07: window %d x %d -> %s\n", target.width(), target.height(), view.out.c_str());
    };
    for (int frame = 1; !window.should_close(); ++frame) {
        const WindowInput input = window.poll();
        view.azimuth_deg = std::fmod(view.azimuth_deg - 0.3 * input.drag_x, 360.0);
        view.elevation_deg = std::clamp(view.elevation_deg + 0.3 * input.drag_y, -89.0, 89.0);
        view.distance_scale = std::clamp(view.distance_scale * std::pow(0.9, input.scroll), 0.05, 20.0);
        bool new_table = false;
        for (int key : input.keys) {
            if (key == GLFW_KEY_ESCAPE) window.close();
            if (key == GLFW_KEY_M) mip = true;
            if (key == GLFW_KEY_C) mip = false;
            if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_KP_ADD) { scene.step_mm *= 1.25f; new_table = true; }
            if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) { scene.step_mm /= 1.25f; new_table = true; }
            if (key == GLFW_KEY_T) {
                tf_index = (tf_index + 1) % tf_names.size();
                tf = load_transfer_function(tf_names[tf_index]);
                new_table = true;
            }
            if (key == GLFW_KEY_S) save();
        }
        if (new_table) {   // opacity correction depends on the step (docs/03, eq. 3)
            scene.table = make_table(tf, volume, scene.step_mm);
            upload_transfer_texture(scene.table, scene.transfer_texture);
            upload_cell_texture(scene.volume, &scene.table, scene.skip, scene.composite_cells);
            if (bounds) upload_surface(scene.volume, visible_cells(scene.volume.cells, scene.table), scene.composite_surface);
            if (settings.preintegrate) {
                scene.preintegrated = make_preintegrated(tf, volume, scene.step_mm);
                upload_preintegration_texture(scene.preintegrated, scene.preintegration_texture);
            }
        }
        window.framebuffer_size(width, height);
        if (width < 1 || height < 1) continue;   // minimised
        target.resize(width, height);
        if (bounds) bounds->resize(width, height);
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), view.azimuth_deg,
                                           view.elevation_deg, view.fov_deg, width, height, view.distance_scale);
        const auto t0 = std::chrono::steady_clock::now();
        draw(programs[mip ? 1 : 0], mip, scene, camera, target, bounds);
        glFinish();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        check_gl("drawing a frame");
        target.blit_to_window(width, height);
        window.swap_buffers();
        char title[160];
        std::snprintf(title, sizeof title, "ch07  %s  %s  step %.3g mm  %.1f ms/frame", mip ? "MIP" : "composite",
                      mip ? "" : tf_names[tf_index].c_str(), double(scene.step_mm), ms);
        window.set_title(title);
        if (settings.window_frames > 0 && frame >= settings.window_frames) {
            save();
            break;
        }
    }
    return 0;
}

int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 07: the GPU raycaster, chapter 04's loop in a GLSL fragment shader "
                 "(headless OSMesa, or a GLFW window with --window).",
                 "ch07_gpu_raycaster"};
    add_common_options(app, settings.common, "ch07_gpu_raycaster");
    app.add_option("--ray", settings.ray, "composite: front to back with early termination (chapter 04); "
                                          "max: maximum intensity projection (chapter 02)")
        ->check(CLI::IsMember({"composite", "max"}))->capture_default_str();
    app.add_option("--tf", settings.tf,
                   "transfer function: a preset (ct-bone, grey) or a .tf file (default: ct-bone on "
                   "int16 data such as the CT; data/tf/phantom.tf otherwise)");
    app.add_option("--ert", settings.ert_epsilon,
                   "early ray termination: stop a ray once its opacity reaches 1 - EPS (default 1/512); "
                   "0: only once it is exactly 1, which changes nothing")
        ->check(number_in(0.0, 1.0))->capture_default_str();
    app.add_option("--interp", settings.interpolation, "reconstruction: linear (texture unit) or nearest (texelFetch)")
        ->check(CLI::IsMember({"nearest", "linear"}))->capture_default_str();
    app.add_option("--grey", settings.grey,
                   "LO,HI: the MIP's data values shown black and white, chapter 02's --window (default: "
                   "0,2000 on int16 data such as the CT; the value range otherwise)");
    app.add_option("--texture-format", settings.texture_format,
                   "auto: R8 / R16 (normalised) / R32F after the voxel type; r32f: always float")
        ->check(CLI::IsMember({"auto", "r32f"}))->capture_default_str();
    app.add_option("--skip", settings.skip,
                   "empty-space skipping by chapter 06's macro cells, " + std::to_string(kCellVoxels) +
                       "^3 voxels here (only samples that cannot change the pixel are left out: the image is the same)")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_option("--ray-bounds", settings.ray_bounds,
                   "on: first draw the surface of the cells to sample, so that each ray walks only between where it "
                   "first and last meets one (chapter 06's ray bounds; the same image). Needs --skip on; composite "
                   "--preintegrate walks no cells and takes none, nor does a camera inside the volume")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_flag("--window", settings.window,
                 "open a window (drag: orbit, wheel: zoom, M/C: MIP/composite, +/-: step, T: transfer "
                 "function, S: save --out, Esc: quit); chapter 02's --window LO,HI is --grey here");
    app.add_option("--window-frames", settings.window_frames,
                   "with --window: render N frames, save the last to --out and exit (for tests)")
        ->check(CLI::Range(1, 100000));
    app.add_option("--jitter", settings.jitter,
                   "on: move each ray's samples by an offset hashed from its pixel, chapter 05's (no wood "
                   "grain; the same image every run); off: chapter 04's midpoints")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    app.add_flag("--shade", settings.shade, "light each sample by chapter 05's Blinn-Phong with a headlight (composite)");
    app.add_flag("--preintegrate", settings.preintegrate,
                 "classify segments between samples by chapter 05's pre-integrated 2D table (composite)");

    return run_chapter(app, argc, argv, [&] {
        CommonOptions& common = settings.common;
        if (settings.window_frames > 0 && !settings.window) throw std::invalid_argument("--window-frames needs --window");
        if (settings.window && common.frames > 0) throw std::invalid_argument("--frames times headless frames: leave out --window");

        // ---- the volume and the transfer function (the CPU chapters' objects) ------------------
        const Volume volume = open_volume(common.volume);
        const double smallest_spacing = std::min({volume.spacing_mm.x, volume.spacing_mm.y, volume.spacing_mm.z});
        Scene scene;
        scene.step_mm = resolve_step_mm(common, volume);   // --step, or by --quality a share of the smallest spacing
        scene.ert_epsilon = settings.ert_epsilon;
        scene.grey = resolve_grey_window(settings.grey, volume, "--grey");   // chapter 02's rule (common/grey_window.h)
        settings.tf = resolve_tf(settings.tf, volume);
        const TransferFunction tf = load_transfer_function(settings.tf);
        scene.table = make_table(tf, volume, scene.step_mm);
        // Chapter 05's shading constants: VTK's coefficients, the floor in value units per mm (docs/05, eq. 3).
        scene.shading.gradient_floor_per_mm =
            settings.gradient_floor * (volume.value_max - volume.value_min) / float(smallest_spacing);
        if (settings.preintegrate) scene.preintegrated = make_preintegrated(tf, volume, scene.step_mm);

        // ---- a context: headless OSMesa, or the window's ----------------------------------------
        // llvmpipe reads LP_NUM_THREADS when the context is made: --threads sets it.
        if (common.threads > 0) setenv("LP_NUM_THREADS", std::to_string(common.threads).c_str(), 1);
        std::unique_ptr<HeadlessContext> headless;
        std::unique_ptr<AppWindow> window;
        if (settings.window) window = std::make_unique<AppWindow>(common.width, common.height, "ch07_gpu_raycaster");
        else headless = std::make_unique<HeadlessContext>();
        const std::string renderer = check_renderer("ch07: ", common.frames == 0);
        GLuint vertex_array = 0;   // a core profile draws only with a vertex array bound (ours is empty)
        glGenVertexArrays(1, &vertex_array);
        glBindVertexArray(vertex_array);

        // ---- the textures: volume (3D) and transfer function (1D) -------------------------------
        scene.volume = upload_volume_texture(volume, settings.texture_format == "r32f" ? TextureFormat::r32f
                                                                                       : TextureFormat::automatic);
        scene.transfer_texture = upload_transfer_texture(scene.table);
        scene.skip = settings.skip == "on";
        scene.composite_cells = upload_cell_texture(scene.volume, &scene.table, scene.skip);
        scene.mip_cells = upload_cell_texture(scene.volume, nullptr, scene.skip);
        if (settings.preintegrate) scene.preintegration_texture = upload_preintegration_texture(scene.preintegrated);
        scene.preintegrate = settings.preintegrate;

        // ---- the ray bounds: the surface of each ray function's sampled cells -----------------------
        // (Headless, only the one ray function's; the window can switch between the two.)
        const bool mip = settings.ray == "max";
        std::unique_ptr<RayBoundsPass> bounds;
        if (settings.ray_bounds == "on" && scene.skip && (window || mip || !settings.preintegrate)) {
            bounds = std::make_unique<RayBoundsPass>(common.width, common.height);
            if (window || !mip) upload_surface(scene.volume, visible_cells(scene.volume.cells, scene.table), scene.composite_surface);
            if (window || mip) upload_surface(scene.volume, brighter_cells(scene.volume.cells, scene.grey.lo), scene.mip_surface);
        }

        if (window) {
            std::vector<std::string> tf_names = {settings.tf};
            for (const auto& name : transfer_function_preset_names())
                if (name != settings.tf) tf_names.push_back(name);
            return run_window(*window, settings, scene, volume, tf_names, bounds.get());
        }

        // ---- headless: draw into a float framebuffer, read it back -----------------------------
        const GLuint program = load_raycaster(settings.ray, settings);
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(), common.azimuth_deg,
                                           common.elevation_deg, common.fov_deg, common.width, common.height,
                                           common.distance_scale);
        RenderTarget target(common.width, common.height);
        bool took_ray_bounds = false;   // for the report: whether the frames took them
        auto render = [&] {
            took_ray_bounds = draw(program, mip, scene, camera, target, bounds.get());
            glFinish();   // the frame is done when the pipeline is, not when the call returns
        };
        const auto t0 = std::chrono::steady_clock::now();
        FrameStats stats;
        if (common.frames > 0) stats = time_frames(common.frames, render);
        else render();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        check_gl("drawing");
        const char* ray_bounds = took_ray_bounds ? "on" : "off";
        const Image image = target.read_image();
        const std::uint64_t samples = target.read_sample_count();

        // ---- write the image ------------------------------------------------------------------
        write_image(image, common.out);
        const char* threads = std::getenv("LP_NUM_THREADS");
        if (common.frames > 0) {
            std::printf("%s\n", frames_json("07_gpu_raycaster", common.width, common.height, scene.step_mm,
                                            threads ? std::atoi(threads) : default_thread_count(), stats, samples,
                                            {{"ray", json_string(settings.ray)},
                                             {"interp", json_string(settings.interpolation)},
                                             {"texture", json_string(scene.volume.format_name)},
                                             {"jitter", json_string(settings.jitter)},
                                             {"ray_bounds", json_string(ray_bounds)},
                                             {"shade", settings.shade ? "true" : "false"},
                                             {"preintegrate", settings.preintegrate ? "true" : "false"},
                                             {"gl_renderer", json_string(renderer)}})
                                    .c_str());
        } else {
            std::printf("ch07: %s as %s, %d x %d rays, step %.4g mm, --ray %s --jitter %s --ray-bounds %s%s%s: "
                        "%llu samples, %.1f ms -> %s\n",
                        volume.name.c_str(), scene.volume.format_name, common.width, common.height,
                        double(scene.step_mm), settings.ray.c_str(), settings.jitter.c_str(), ray_bounds,
                        settings.shade ? " --shade" : "", settings.preintegrate ? " --preintegrate" : "",
                        (unsigned long long)samples, ms, common.out.c_str());
        }
        return 0;
    });
}
