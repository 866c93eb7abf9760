// Exercise 03.opacity_correction (docs/03_back_to_front.md, "Exercises"): the opacity of a step
// of s mm from the transfer function's opacity per unit length Delta_0,
//     alpha_s = 1 - (1 - alpha)^(s / Delta_0)                        (docs/03, eq. 3)
// so that the picture does not change when the step does.
#include <cmath>
#include <iomanip>

#include <gtest/gtest.h>

#include "transfer_function.h"

TEST(OpacityCorrection, MatchesTheReferenceValues) {
    struct Case {
        float alpha, step_mm, unit_mm, want;
    };
    // accuracy.md section 4: alpha 0.5 at half the unit step is 1 - sqrt(0.5).
    const Case cases[] = {{0.5f, 0.5f, 1.0f, 0.292893219f}, {0.3f, 1.0f, 1.0f, 0.3f},
                          {0.8f, 2.0f, 1.0f, 0.96f},        {0.5f, 1.0f, 2.0f, 0.292893219f},
                          {0.1f, 0.25f, 1.0f, 0.0259963f},  {0.9f, 3.0f, 1.0f, 0.999f}};
    for (const Case& c : cases) {
        EXPECT_NEAR(corrected_opacity(c.alpha, c.step_mm, c.unit_mm), c.want, 2e-6f)
            << std::setprecision(6) << "opacity " << c.alpha << " per " << c.unit_mm
            << " mm, for a step of " << c.step_mm << " mm";
    }
}

TEST(OpacityCorrection, ThinStepsLetThroughWhatOneThickStepDoes) {
    // n steps of 1/n mm each let through (1 - alpha_{1/n})^n: the same as one step of 1 mm,
    // 1 - alpha, whatever n.  This is why the picture keeps its look when --step changes.
    for (float alpha : {0.01f, 0.1f, 0.5f, 0.9f, 0.99f}) {
        for (int n : {2, 3, 10, 64}) {
            const float thin = corrected_opacity(alpha, 1.0f / float(n), 1.0f);
            const double let_through = std::pow(1.0 - double(thin), n);
            EXPECT_NEAR(let_through, 1.0 - alpha, 2e-5)
                << std::setprecision(6) << n << " steps of 1/" << n << " mm with opacity " << alpha
                << " per mm let through " << let_through << " of the light, one step of 1 mm lets through "
                << 1.0 - alpha << ": the picture would change with --step";
        }
    }
}

TEST(OpacityCorrection, ClearStaysClearAndOpaqueStaysOpaque) {
    for (float step_mm : {0.01f, 0.4785156f, 1.0f, 4.0f}) {
        EXPECT_EQ(corrected_opacity(0.0f, step_mm, 1.0f), 0.0f)
            << std::setprecision(6) << "a clear medium, step " << step_mm << " mm";
        EXPECT_EQ(corrected_opacity(1.0f, step_mm, 1.0f), 1.0f)
            << std::setprecision(6) << "an opaque medium, step " << step_mm << " mm";
    }
}

TEST(OpacityCorrection, TheTableHoldsTheCorrectedOpacity) {
    // A medium of opacity 0.2 per mm and colour (1, 0.5, 0.25), tabulated for steps of 0.25 mm.
    const TransferFunction tf = parse_transfer_function(
        "unit_distance_mm 1\nopacity 0 0.2\nopacity 1 0.2\ncolour 0 1 0.5 0.25\ncolour 1 1 0.5 0.25\n", "uniform.tf");
    const TransferTable table(tf, 0.25f, 0.0f, 1.0f);
    const float want = 1.0f - std::pow(0.8f, 0.25f);
    EXPECT_NEAR(table.lookup(0.5f).a, want, 1e-6f) << "the table's opacity for a step of 0.25 mm";
    EXPECT_NEAR(table.lookup(0.5f).g, 0.5f * want, 1e-6f) << "the table's colour is premultiplied by that opacity";
}
