# Hardening (docs/hardening.md): fuzz regressions, bad input end to end, resource limits, atomic
# output and SIGINT, determinism across --threads.  ctest -L hardening (and -L determinism).
vr_add_gtest(test_parser_regressions LABEL "hardening;unit" SOURCES test_parser_regressions.cpp)

add_executable(images_identical images_identical.cpp)
target_link_libraries(images_identical PRIVATE common)

set(hardening_scripts ${CMAKE_CURRENT_SOURCE_DIR})
set(hardening_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# vr_add_hardening_test(NAME SCRIPT ARGS ... [LABELS l ...] [TIMEOUT s]): runs `sh SCRIPT ARGS`;
# exit 77 means "cannot run here" (skipped).
function(vr_add_hardening_test name script)
  cmake_parse_arguments(ARG "" "TIMEOUT" "ARGS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME hardening.${name} COMMAND sh ${hardening_scripts}/${script} ${ARG_ARGS})
  set_tests_properties(hardening.${name} PROPERTIES LABELS "hardening;${ARG_LABELS}"
                       SKIP_RETURN_CODE 77 TIMEOUT ${ARG_TIMEOUT})
endfunction()

# ---- chapter 01 end to end: bad input, resource limits, atomic output ----------------------------
if(TARGET ch01_rays_and_boxes)
  set(ch01 $<TARGET_FILE:ch01_rays_and_boxes>)
  # One test per case that bad_input.sh lists; an edit of the script reconfigures.
  execute_process(COMMAND sh ${hardening_scripts}/bad_input.sh - - list
                  OUTPUT_VARIABLE bad_input_cases OUTPUT_STRIP_TRAILING_WHITESPACE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${hardening_scripts}/bad_input.sh)
  string(REGEX REPLACE "[ \n]+" ";" bad_input_cases "${bad_input_cases}")
  foreach(case IN LISTS bad_input_cases)
    vr_add_hardening_test(bad_input.${case} bad_input.sh
      ARGS ${ch01} ${hardening_work}/bad_input.${case} ${case})
  endforeach()
  foreach(case huge_header short_claim volume_too_big image_too_big)
    vr_add_hardening_test(limits.${case} resource_limits.sh
      ARGS ${ch01} ${hardening_work}/limits.${case} ${case})
  endforeach()
  vr_add_hardening_test(output.failed_run atomic_output.sh
    ARGS ${ch01} ${hardening_work}/output.failed_run failed_run)
  vr_add_hardening_test(output.sigint_write atomic_output.sh
    ARGS ${ch01} ${hardening_work}/output.sigint_write sigint_write TIMEOUT 300)
endif()

# Each marching chapter's own number options, for its bad_input cases below.
set(own_cases_02 nan_iso infinite_window)
set(own_cases_04 nan_ert)
set(own_cases_05 nan_ert nan_start_offset infinite_window)
set(own_cases_06 nan_ert infinite_window)

# Each chapter's other ray functions and options that change how a ray is cast, checked for
# determinism too (NAME|OPTIONS, the test determinism.chNN.NAME), besides its default options
# ("|", the test determinism.chNN), which every chapter has.
set(determinism_variants_02 "min|--ray min" "average|--ray average" "first_hit|--ray first-hit")
set(determinism_variants_05 "max|--ray max" "shade|--shade" "preintegrate|--preintegrate")
set(determinism_variants_06 "max|--ray max" "one_at_a_time|--simd off --tiles off --ray-bounds off")

# What the ThreadSanitizer stage builds (the tsan preset, scripts/test_tsan.sh): every CPU
# chapter, the image comparison, and a program with a data race on purpose (race_on_purpose.cpp).
add_executable(race_on_purpose race_on_purpose.cpp)
target_link_libraries(race_on_purpose PRIVATE common)
add_custom_target(thread_checks DEPENDS images_identical race_on_purpose)
vr_add_hardening_test(tsan.sees_a_race tsan_sees_a_race.sh ARGS $<TARGET_FILE:race_on_purpose> LABELS tsan)

# ---- every CPU chapter that exists: determinism, and SIGINT during a long render -----------------
# Chapters 01-06 run on the CPU; chapter NN's target is chNN_<folder name without NN_>.
foreach(number 01 02 03 04 05 06)
  file(GLOB folder LIST_DIRECTORIES true "${CMAKE_SOURCE_DIR}/chapters/${number}_*")
  if(NOT folder)
    continue()
  endif()
  get_filename_component(folder_name "${folder}" NAME)
  string(REGEX REPLACE "^[0-9][0-9]_" "" topic "${folder_name}")
  set(chapter ch${number}_${topic})
  if(NOT TARGET ${chapter})
    continue()
  endif()
  foreach(variant IN ITEMS "|" ${determinism_variants_${number}})
    string(FIND "${variant}" "|" bar)
    string(SUBSTRING "${variant}" 0 ${bar} variant_name)
    math(EXPR after_bar "${bar} + 1")
    string(SUBSTRING "${variant}" ${after_bar} -1 variant_options)
    separate_arguments(variant_options UNIX_COMMAND "${variant_options}")
    set(name determinism.${chapter})
    if(variant_name)
      string(APPEND name .${variant_name})
    endif()
    vr_add_hardening_test(${name} determinism.sh
      ARGS $<TARGET_FILE:${chapter}> $<TARGET_FILE:images_identical> ${hardening_work}/${name} ${CRANIUM_PATH}
           ${variant_options}
      LABELS determinism TIMEOUT 600)
  endforeach()
  add_dependencies(thread_checks ${chapter})
  vr_add_hardening_test(output.sigint_render.${chapter} atomic_output.sh
    ARGS $<TARGET_FILE:${chapter}> ${hardening_work}/output.sigint_render.${chapter} sigint_render
    TIMEOUT 300)
  # Volumes that read but frame badly (a point or infinite box crashed ch02 and ch03), steps
  # too fine to count in an int or beyond float (they rendered black, silently), and NaN where a
  # number is due (CLI11's Range lets it through; --azimuth nan crashed ch02-05): every
  # chapter that marches must refuse them in one line, its own options too.  Chapter 01 runs
  # every case above; own_cases_NN (above the loop) are chapter NN's own options.
  if(NOT number STREQUAL "01")
    foreach(case single_voxel flat_axis tiny_spacing huge_spacing all_nan corrupt_gzip step_too_fine step_beyond_float
                 nan_azimuth ${own_cases_${number}})
      vr_add_hardening_test(bad_input.${chapter}.${case} bad_input.sh
        ARGS $<TARGET_FILE:${chapter}> ${hardening_work}/bad_input.${chapter}.${case} ${case})
    endforeach()
  endif()
endforeach()
