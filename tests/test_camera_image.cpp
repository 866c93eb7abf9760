// The orbit camera's conventions (common/camera.h) and the image writer (common/image.h).
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "camera.h"
#include "image.h"

TEST(Camera, AzimuthZeroLooksFromPlusYTowardsMinusY) {
    const Camera camera = orbit_camera({0, 0, 0}, {100, 200, 50}, 0.0, 0.0, 30.0, 64, 64);
    EXPECT_NEAR(camera.forward.y, -1.0, 1e-12);
    EXPECT_NEAR(camera.up.z, 1.0, 1e-12);
    EXPECT_NEAR(camera.eye_mm.x, 50.0, 1e-9);
    // d = R / sin(15 deg), R = half the diagonal.
    const double radius = 0.5 * std::sqrt(100.0 * 100 + 200 * 200 + 50 * 50);
    EXPECT_NEAR(camera.eye_mm.y - 100.0, radius / std::sin(glm::radians(15.0)), 1e-9);
    // Image +x is world -x when looking along -y with +z up.
    EXPECT_NEAR(camera.right.x, -1.0, 1e-12);
}

TEST(Camera, AzimuthAndElevationFollowTheFormula) {
    const double a = glm::radians(40.0), e = glm::radians(25.0);
    const Camera camera = orbit_camera({0, 0, 0}, {2, 2, 2}, 40.0, 25.0, 30.0, 32, 32);
    const glm::dvec3 expected_dir(-std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e));
    const glm::dvec3 from_centre = glm::normalize(camera.eye_mm - glm::dvec3(1.0));
    EXPECT_NEAR(glm::length(from_centre - expected_dir), 0.0, 1e-12);
}

TEST(Camera, PixelRaysSpanTheFieldOfView) {
    const Camera camera = orbit_camera({0, 0, 0}, {1, 1, 1}, 0.0, 0.0, 30.0, 2, 2);
    const Ray top = camera.ray_through_pixel(0, 0), bottom = camera.ray_through_pixel(0, 1);
    EXPECT_GT(top.direction.z, 0.0);       // row 0 is the top row
    EXPECT_LT(bottom.direction.z, 0.0);
    EXPECT_NEAR(glm::length(top.direction), 1.0, 1e-12);
}

TEST(Camera, PixelOfIsTheInverseOfRayThroughPixel) {
    const Camera camera = orbit_camera({0, 0, 0}, {240, 240, 160}, 54.6, 34.6, 30.0, 64, 48);
    for (int y = 0; y < 48; y += 7)
        for (int x = 0; x < 64; x += 5)
            for (double t : {10.0, 300.0, 2000.0}) {
                const Ray ray = camera.ray_through_pixel(x, y);
                const Camera::ImagePoint q = camera.pixel_of(ray.origin + t * ray.direction);
                ASSERT_TRUE(q.in_front);
                EXPECT_NEAR(q.x, x, 1e-9);
                EXPECT_NEAR(q.y, y, 1e-9);
            }
    EXPECT_FALSE(camera.pixel_of(camera.eye_mm - camera.forward).in_front);   // behind the eye
    EXPECT_FALSE(camera.pixel_of(camera.eye_mm + camera.right).in_front);     // in its plane
}

TEST(Image, PngAndExrRoundTripWithoutTemporaryFiles) {
    const auto dir = std::filesystem::temp_directory_path() / ("vr_image_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    Image image(3, 2);
    image.at(0, 0) = {1.0f, 0.5f, 0.0f, 1.0f};
    image.at(2, 1) = {0.25f, 2.0f, -1.0f, 1.0f};   // out of range values clamp in PNG
    write_image(image, (dir / "a.png").string());
    write_image(image, (dir / "a.exr").string());
    const Image png = read_image((dir / "a.png").string());
    const Image exr = read_image((dir / "a.exr").string());
    EXPECT_NEAR(png.at(0, 0).g, 128.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(png.at(2, 1).r, 64.0f / 255.0f, 1e-6f);
    EXPECT_EQ(png.at(2, 1).g, 1.0f);
    EXPECT_EQ(png.at(2, 1).b, 0.0f);
    EXPECT_EQ(exr.at(2, 1).g, 2.0f);
    EXPECT_EQ(exr.at(2, 1).b, -1.0f);
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) { (void)entry; ++files; }
    EXPECT_EQ(files, 2) << "a temporary file was left behind";
    std::filesystem::remove_all(dir);
}

TEST(Image, BadPathsAreClearErrors) {
    Image image(1, 1);
    try {
        write_image(image, "/nonexistent_dir_vr/x.png");
        FAIL();
    } catch (const ImageFileError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_vr/x.png"), std::string::npos);
    }
    EXPECT_THROW(write_image(image, "x.jpg"), ImageFileError);
}
