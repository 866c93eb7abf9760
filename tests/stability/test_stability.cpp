// Runs every stability case twice: with the project's fix (error <= bound) and with the naive
// method (error > bound).  Case list and rationale: stability_cases.h and the cases_*.cpp files.
#include <cstdio>

#include <gtest/gtest.h>

#include "stability_cases.h"

namespace {

std::vector<StabilityCase> all_cases() {
    std::vector<StabilityCase> cases;
    for (auto part : {geometry_cases, sampling_cases, compositing_cases})
        for (StabilityCase& c : part()) cases.push_back(std::move(c));
    return cases;
}

class Stability : public ::testing::TestWithParam<StabilityCase> {};

}  // namespace

TEST_P(Stability, FixHolds) {
    const StabilityCase& c = GetParam();
    const double error = c.error(true);
    std::printf("[stability] %-28s fix   %.6g  (bound %.3g; %s)\n", c.name.c_str(), error, c.bound,
                c.metric.c_str());
    EXPECT_LE(error, c.bound) << c.metric;
}

TEST_P(Stability, NaiveFails) {
    const StabilityCase& c = GetParam();
    const double error = c.error(false);
    std::printf("[stability] %-28s naive %.6g  (bound %.3g; %s)\n", c.name.c_str(), error, c.bound,
                c.metric.c_str());
    EXPECT_GT(error, c.bound) << "the naive method should fail this case, or the case cannot fail: "
                              << c.metric;
}

INSTANTIATE_TEST_SUITE_P(Cases, Stability, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<StabilityCase>& param) { return param.param.name; });
