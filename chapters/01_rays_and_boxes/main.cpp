// Chapter 01: rays and the slab test (docs/01_rays_and_boxes.md).
//
// One ray per pixel from the orbit camera, intersected with the volume's bounding box by the
// slab method.  No voxel is read yet: the picture is the length of each ray's path through the
// box (grey, --show length) or the face where the ray enters (colour, --show face), so a student
// can check the geometry by eye before any sampling happens.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "camera.h"
#include "cli.h"
#include "frame_timer.h"
#include "image.h"
#include "parallel_rows.h"
#include "ray_box.h"
#include "volume_source.h"

// ---- settings -------------------------------------------------------------------------------
struct Settings {
    CommonOptions common;        // --volume, --out, --width, ... (common/cli.h)
    std::string show = "length"; // length: path length through the box; face: the entry face
};

// ---- the ray through the box ------------------------------------------------------------------
// Which face the ray enters through: the face whose plane is nearest the entry point (docs/01, eq. 3).
// Returns 0..5 for -x, +x, -y, +y, -z, +z, or 6 when the camera is inside the box.
int entry_face(const Ray& ray, glm::vec3 box_min, glm::vec3 box_max, float t_near) {
    // [exercise:entry_face] the face whose plane is nearest the entry point
    if (t_near <= 0.0f) return 6;
    const glm::vec3 p = glm::vec3(ray.origin) + t_near * glm::vec3(ray.direction);
    const glm::vec3 extent = box_max - box_min;
    int best = 6;
    float best_distance = INFINITY;
    for (int axis = 0; axis < 3; ++axis) {
        const float to_min = std::abs(p[axis] - box_min[axis]) / extent[axis];
        const float to_max = std::abs(p[axis] - box_max[axis]) / extent[axis];
        if (to_min < best_distance) { best_distance = to_min; best = 2 * axis; }
        if (to_max < best_distance) { best_distance = to_max; best = 2 * axis + 1; }
    }
    return best;
    // [/exercise:entry_face] stub: return 6;
}

glm::vec4 shade_hit(const Settings& settings, const Ray& ray, const RayBoxHit& hit,
                    glm::vec3 box_min, glm::vec3 box_max) {
    // Path length through the box, as a fraction of the box's diagonal (the longest possible).
    const float diagonal = glm::length(box_max - box_min);
    const float length = std::clamp((hit.t_far - hit.t_near) / diagonal, 0.0f, 1.0f);
    if (settings.show == "length") return glm::vec4(glm::vec3(length), 1.0f);
    // Face colours: x red, y green, z blue; the + faces bright, the - faces dark; inside white.
    static const glm::vec3 face_colour[7] = {{0.5f, 0.1f, 0.1f}, {1.0f, 0.3f, 0.3f},
                                             {0.1f, 0.5f, 0.1f}, {0.3f, 1.0f, 0.3f},
                                             {0.1f, 0.1f, 0.5f}, {0.3f, 0.3f, 1.0f},
                                             {1.0f, 1.0f, 1.0f}};
    const int face = entry_face(ray, box_min, box_max, hit.t_near);
    return glm::vec4(face_colour[face] * (0.4f + 0.6f * length), 1.0f);
}

int main(int argc, char** argv) {
    Settings settings;
    CLI::App app{"Chapter 01: one ray per pixel, intersected with the volume's box by the slab method.",
                 "ch01_rays_and_boxes"};
    add_common_options(app, settings.common, "ch01_rays_and_boxes");
    app.add_option("--show", settings.show,
                   "length: path length through the box as grey (1 = the box diagonal); "
                   "face: the entry face (x red, y green, z blue; + faces bright; white = camera inside)")
        ->check(CLI::IsMember({"length", "face"}))->capture_default_str();

    return run_chapter(app, argc, argv, [&] {
        const CommonOptions& common = settings.common;

        // ---- the volume: only its box matters in this chapter --------------------------------
        const Volume volume = open_volume(common.volume);
        const glm::vec3 box_min(volume.bounds_min_mm()), box_max(volume.bounds_max_mm());

        // ---- the camera -----------------------------------------------------------------------
        const Camera camera = orbit_camera(volume.bounds_min_mm(), volume.bounds_max_mm(),
                                           common.azimuth_deg, common.elevation_deg, common.fov_deg,
                                           common.width, common.height, common.distance_scale);
        const int threads = resolve_threads(common);

        // ---- one ray per pixel, intersected with the box (docs/01, eq. 1-3) -------------------
        Image image(common.width, common.height);
        std::vector<int> hits_per_row(common.height);
        auto render = [&] {
            // [quote:ray_loop] each row in parallel; per pixel: its ray, the box, a colour
            parallel_rows(common.height, threads, [&](int y) {
                int hits = 0;
                for (int x = 0; x < common.width; ++x) {
                    const Ray ray = camera.ray_through_pixel(x, y);
                    const RayBoxHit hit = intersect_ray_box(glm::vec3(ray.origin),
                                                            glm::vec3(ray.direction), box_min, box_max);
                    image.at(x, y) = hit.hit ? shade_hit(settings, ray, hit, box_min, box_max)
                                             : glm::vec4(0.0f);
                    hits += hit.hit;
                }
                hits_per_row[y] = hits;
            });
            // [/quote:ray_loop]
        };

        const auto t0 = std::chrono::steady_clock::now();
        if (common.frames > 0) {
            const FrameStats stats = time_frames(common.frames, render);
            long long hits = 0;
            for (int h : hits_per_row) hits += h;
            std::printf("%s\n", frames_json("01_rays_and_boxes", common.width, common.height, 0.0,
                                            threads, stats, (std::uint64_t)hits).c_str());
        } else {
            render();
        }
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

        // ---- write the image ------------------------------------------------------------------
        write_image(image, common.out);
        if (common.frames == 0) {
            long long hits = 0;
            for (int h : hits_per_row) hits += h;
            std::printf("ch01: %s box %.1f x %.1f x %.1f mm, %d x %d rays, %lld hit the box, %.1f ms -> %s\n",
                        volume.name.c_str(), box_max.x, box_max.y, box_max.z, common.width, common.height,
                        hits, ms, common.out.c_str());
        }
        return 0;
    });
}
