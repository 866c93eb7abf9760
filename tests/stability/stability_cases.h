// The stability suite (ctest -L stability; docs/05_making_it_right.md, "The stability suite").
//
// Each case is one pitfall of ../shared/reference/pitfalls.md (or accuracy.md) that applies to
// the CPU path (the GL path's are GL tests that carry the label stability too, listed in
// tests/gl/CMakeLists.txt), written as a function error(fix) that measures how wrong a result is,
// with the project's fix switched on (fix = true) or replaced by the naive method (fix = false).  The
// suite asserts both sides: error(true) <= bound (the fix holds) and error(false) > bound (the
// naive method really fails, so the case can tell the two apart).  test_stability.cpp prints
// both numbers for every case.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

struct StabilityCase {
    std::string name;                        // a gtest-safe identifier
    std::string metric;                      // what error() returns, in words and units
    double bound;                            // the fix must stay at or below; naive must exceed
    std::function<double(bool fix)> error;
};

// How gtest prints a case (in --gtest_list_tests and in a failure): its name, not its bytes.
inline void PrintTo(const StabilityCase& c, std::ostream* os) { *os << c.name; }

// The cases, by topic (one .cpp each).
std::vector<StabilityCase> geometry_cases();      // slab test, large coordinates, odd width,
                                                  // anisotropic spacing, the residual step, the
                                                  // eye inside, the step in texture units
std::vector<StabilityCase> sampling_cases();      // thin feature, wood grain, jitter seeded from
                                                  // the clock, sharp transfer function, opacity
                                                  // versus step
std::vector<StabilityCase> compositing_cases();   // compositing order, early termination,
                                                  // zero gradients, gradient estimators, the
                                                  // Shepp-Logan float flip, skipping cells
                                                  // without their border
