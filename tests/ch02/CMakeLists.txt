# Chapter 02 (docs/02_sampling.md): the program's images against the analytic ground truth.
vr_add_gtest(test_ch02_sampling LABEL "unit;ch02" SOURCES test_ch02_sampling.cpp)
target_compile_definitions(test_ch02_sampling PRIVATE CH02_PROGRAM="$<TARGET_FILE:ch02_sampling>")
add_dependencies(test_ch02_sampling ch02_sampling)
