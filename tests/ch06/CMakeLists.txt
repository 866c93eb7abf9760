# Chapter 06 (making it fast): the macro-cell grid and its walk, and the program's image against
# chapter 04's (composite) and chapter 05's (MIP, --jitter off), bit for bit.
vr_add_gtest(test_ch06_macro_cells LABEL unit SOURCES test_macro_cells.cpp)
vr_add_gtest(test_ch06_program LABEL "unit;ch06" SOURCES test_ch06_program.cpp)
target_compile_definitions(test_ch06_program PRIVATE CH06_PROGRAM="$<TARGET_FILE:ch06_making_it_fast>"
                                                     CH05_PROGRAM="$<TARGET_FILE:ch05_making_it_right>"
                                                     CH04_PROGRAM="$<TARGET_FILE:ch04_front_to_back>")
add_dependencies(test_ch06_program ch06_making_it_fast ch05_making_it_right ch04_front_to_back)

# The speed-vs-accuracy sweep's C++ helper (bench/sweep.py, docs/speed_vs_accuracy.md): exact
# phantom images from tests/support/ground_truth.h, and image errors.  Built with the tests
# because it shares their ground truth.
add_executable(sweep_tool ${PROJECT_SOURCE_DIR}/bench/sweep_tool.cpp)
target_link_libraries(sweep_tool PRIVATE test_support common)
vr_add_gtest(test_ch06_ray_bounds LABEL unit SOURCES test_ray_bounds.cpp)
