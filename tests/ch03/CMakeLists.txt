# Chapter 03 (docs/03_back_to_front.md): emission-absorption against the exact solution.
vr_add_gtest(test_ch03_back_to_front LABEL "unit;ch03" SOURCES test_ch03_back_to_front.cpp)
target_compile_definitions(test_ch03_back_to_front PRIVATE CH03_PROGRAM="$<TARGET_FILE:ch03_back_to_front>")
add_dependencies(test_ch03_back_to_front ch03_back_to_front)
