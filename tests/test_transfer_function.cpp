// The transfer function (common/transfer_function.h): presets, opacity correction, the file
// parser's errors, and the lookup table against the function it tabulates.
#include <gtest/gtest.h>

#include "transfer_function.h"

TEST(TransferFunction, CtBoneIsTheBenchmarkScenes) {
    const TransferFunction tf = load_transfer_function("ct-bone");
    EXPECT_EQ(tf.opacity_at(150.0f), 0.0f);
    EXPECT_EQ(tf.opacity_at(-500.0f), 0.0f);
    EXPECT_NEAR(tf.opacity_at(825.0f), 0.4f, 1e-6f);   // halfway from 150 to 1500
    EXPECT_NEAR(tf.opacity_at(3000.0f), 0.8f, 1e-6f);
    EXPECT_NEAR(tf.colour_at(400.0f).g, 0.60f, 1e-6f);
    EXPECT_NEAR(tf.colour_at(275.0f).r, 0.5f * (0.55f + 0.88f), 1e-6f);
    EXPECT_EQ(tf.unit_distance_mm, 1.0f);
}

TEST(TransferFunction, OpacityCorrectionMatchesTheReference) {
    // accuracy.md section 4: alpha = 0.5 at half the unit step gives 0.292893219.
    EXPECT_NEAR(corrected_opacity(0.5f, 0.5f, 1.0f), 0.292893219f, 1e-7f);
    EXPECT_EQ(corrected_opacity(0.3f, 1.0f, 1.0f), 0.3f);
    EXPECT_EQ(corrected_opacity(1.0f, 0.1f, 1.0f), 1.0f);
    EXPECT_EQ(corrected_opacity(0.0f, 3.0f, 1.0f), 0.0f);
    // Two half steps compose to one full step.
    const float half = corrected_opacity(0.6f, 0.5f, 1.0f);
    EXPECT_NEAR(1.0f - (1.0f - half) * (1.0f - half), 0.6f, 1e-6f);
}

TEST(TransferFunction, TableFollowsTheFunction) {
    const TransferFunction tf = load_transfer_function("ct-bone");
    const TransferTable table(tf, 0.5f, -1024.0f, 3071.0f);
    for (float v = -1024.0f; v <= 3071.0f; v += 7.3f) {
        const float alpha = corrected_opacity(tf.opacity_at(v), 0.5f, 1.0f);
        const glm::vec4 entry = table.lookup(v);
        EXPECT_NEAR(entry.a, alpha, 2e-4f) << v;
        EXPECT_NEAR(entry.g, alpha * tf.colour_at(v).g, 2e-4f) << v;
    }
    EXPECT_EQ(table.lookup(-5000.0f), table.rgba.front());   // clamped at both ends
    EXPECT_EQ(table.lookup(9000.0f), table.rgba.back());
}

namespace {
std::string error_of(const std::string& text) {
    try {
        parse_transfer_function(text, "bad.tf");
    } catch (const TransferFunctionError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(TransferFunction, BadFilesGetOneLineErrorsNamingFileAndLine) {
    EXPECT_NE(error_of("opacity 0 1\n").find("bad.tf: no 'colour"), std::string::npos);
    EXPECT_NE(error_of("colour 0 1 1 1\n").find("bad.tf: no 'opacity"), std::string::npos);
    EXPECT_NE(error_of("opacity 0 1\ncolour 0 1 1 1\nopacity 10 2\n").find("bad.tf:3: opacity 2 is outside [0, 1]"), std::string::npos);
    EXPECT_NE(error_of("opacity 0 x\n").find("bad.tf:1: opacity 'x' is not a finite number"), std::string::npos);
    EXPECT_NE(error_of("opacity 0 nan\n").find("not a finite number"), std::string::npos);
    EXPECT_NE(error_of("opacity 10 1\nopacity 0 1\n").find("bad.tf:2: opacity points must be in increasing order"), std::string::npos);
    EXPECT_NE(error_of("shade on\n").find("bad.tf:1: unknown keyword 'shade'"), std::string::npos);
    EXPECT_NE(error_of("opacity 0 1 7\n").find("bad.tf:1: unexpected '7'"), std::string::npos);
    EXPECT_NE(error_of("colour 0 1 1\n").find("bad.tf:1: missing blue"), std::string::npos);
    EXPECT_NE(error_of("unit_distance_mm 0\n").find("outside"), std::string::npos);
    for (const std::string text : {"opacity 0 x\n", "shade on\n"}) EXPECT_EQ(error_of(text).find('\n'), std::string::npos);
    EXPECT_THROW(load_transfer_function("/nonexistent/x.tf"), TransferFunctionError);
}
