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

# sweep_tool's exact images are what the sweep's phantom errors are measured against: chapter 02's
# average and chapter 05's MIP at a fine step must come close to them (the reconstruction's floor,
# measured 0.0035 and 0.023 at 256 x 256; a truth that forgot to divide the chord integrals by the
# ray's length, or took another window, is off by 0.1 or more), and max without a window is a
# clear error.
set(sweep_phantom --volume shepp-logan:256 --azimuth 30 --elevation 20 --width 96 --height 96)
string(JOIN " " sweep_phantom_words ${sweep_phantom})   # one word for sh -c, split there
add_test(NAME sweep_tool.exact_average_is_chapter_02s
  COMMAND sh -c "\"$1\" truth --ray average --window 0,0.4 $4 --out \"$3/avg_truth.exr\" && \"$2\" --ray average --window 0,0.4 --step 0.2 $4 --out \"$3/avg_ch02.exr\" > /dev/null && \"$1\" compare \"$3/avg_ch02.exr\" \"$3/avg_truth.exr\""
    sh $<TARGET_FILE:sweep_tool> $<TARGET_FILE:ch02_sampling> ${CMAKE_CURRENT_BINARY_DIR} "${sweep_phantom_words}")
add_test(NAME sweep_tool.exact_mip_is_chapter_05s
  COMMAND sh -c "\"$1\" truth --ray max --window 0,1 $4 --out \"$3/mip_truth.exr\" && \"$2\" --ray max --jitter off --window 0,1 --step 0.2 $4 --out \"$3/mip_ch05.exr\" > /dev/null && \"$1\" compare \"$3/mip_ch05.exr\" \"$3/mip_truth.exr\""
    sh $<TARGET_FILE:sweep_tool> $<TARGET_FILE:ch05_making_it_right> ${CMAKE_CURRENT_BINARY_DIR} "${sweep_phantom_words}")
# RMSE below 0.01 (average) and 0.05 (MIP): the regex takes "0.00..." and "0.0[0-4]...".
set_tests_properties(sweep_tool.exact_average_is_chapter_02s PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"rmse\": 0\\.00[0-9]*,")
set_tests_properties(sweep_tool.exact_mip_is_chapter_05s PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "\"rmse\": 0\\.0[0-4][0-9]*,")
add_test(NAME sweep_tool.max_needs_a_window COMMAND sweep_tool truth --ray max ${sweep_phantom} --out unused.exr)
set_tests_properties(sweep_tool.max_needs_a_window PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "--ray max needs --window LO,HI")
