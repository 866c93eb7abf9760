# Chapter 05 (making it right): jitter, gradients and shading, pre-integration; its goldens are in
# tests/golden/ch05.cmake, its stability cases in tests/stability/.
vr_add_gtest(test_ch05_jitter LABEL unit SOURCES test_jitter.cpp)
vr_add_gtest(test_ch05_shading LABEL unit SOURCES test_shading.cpp)
vr_add_gtest(test_ch05_preintegration LABEL unit SOURCES test_preintegration.cpp)
vr_add_gtest(test_ch05_program LABEL "unit;ch05" SOURCES test_ch05_program.cpp)
target_compile_definitions(test_ch05_program PRIVATE CH05_PROGRAM="$<TARGET_FILE:ch05_making_it_right>"
                                                     CH04_PROGRAM="$<TARGET_FILE:ch04_front_to_back>")
add_dependencies(test_ch05_program ch05_making_it_right ch04_front_to_back)
