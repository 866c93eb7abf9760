# Every golden image, the command that makes it, its tolerance and the reason for the tolerance.
# This is the one reviewed place for tolerances (the issue's "one reviewed place").
#
# Default tolerance, OpenImageIO's testsuite (../shared/reference/accuracy.md section 8): a pixel
# fails when a channel differs by more than 1/255 (0.004), the check fails when more than 0.02%
# of pixels fail or any channel differs by more than 3/255 (0.012).  CPU chapters are
# deterministic, so on the reference machine they match exactly; the margin is for another
# compiler or libm rounding a handful of pixels differently.  Never loosen a threshold to make
# a test pass: a legitimate platform variant gets its own golden (NAME.VARIANT.png).
#
# Regenerate every golden: scripts/update_goldens.sh (then open each changed PNG before committing).

add_executable(golden_check golden_check.cpp)
target_link_libraries(golden_check PRIVATE PkgConfig::OIIO)

set(VR_GOLDEN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/golden)
set(VR_GOLDEN_OUT ${CMAKE_BINARY_DIR}/golden_out)

# vr_add_golden(NAME PROGRAM target ARGS ... [FAIL f] [FAILPERCENT p] [HARDFAIL h] [LABELS ...] REASON "...")
function(vr_add_golden name)
  cmake_parse_arguments(ARG "" "PROGRAM;FAIL;FAILPERCENT;HARDFAIL;REASON;VARIANT" "ARGS;LABELS" ${ARGN})
  if(NOT ARG_REASON)
    message(FATAL_ERROR "golden ${name}: give the REASON for its tolerance")
  endif()
  foreach(v FAIL FAILPERCENT HARDFAIL)
    if(NOT DEFINED ARG_${v})
      set(ARG_${v} "")
    endif()
  endforeach()
  if(ARG_FAIL STREQUAL "")
    set(ARG_FAIL 0.004)
  endif()
  if(ARG_FAILPERCENT STREQUAL "")
    set(ARG_FAILPERCENT 0.02)
  endif()
  if(ARG_HARDFAIL STREQUAL "")
    set(ARG_HARDFAIL 0.012)
  endif()
  set(golden_name ${name})
  if(ARG_VARIANT)
    set(golden_name ${name}.${ARG_VARIANT})
  endif()
  add_test(NAME golden.${name}
    COMMAND golden_check
      --golden ${VR_GOLDEN_DIR}/${golden_name}.png
      --actual ${VR_GOLDEN_OUT}/${name}.actual.png
      --diff ${VR_GOLDEN_OUT}/${name}.diff.png
      --fail ${ARG_FAIL} --failpercent ${ARG_FAILPERCENT} --hardfail ${ARG_HARDFAIL}
      -- $<TARGET_FILE:${ARG_PROGRAM}> ${ARG_ARGS})
  set_tests_properties(golden.${name} PROPERTIES LABELS "golden;${ARG_LABELS}")
endfunction()

# Each chapter's goldens: tests/golden/chNN.cmake, included in order after chapter 01's below.
file(GLOB golden_lists "${CMAKE_CURRENT_LIST_DIR}/ch[0-9][0-9].cmake")
list(SORT golden_lists)

# ---- chapter 01: rays and the slab test ------------------------------------------------------
vr_add_golden(ch01_ct_length PROGRAM ch01_rays_and_boxes
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --azimuth 30 --elevation 20 --show length
  REASON "default: deterministic CPU float arithmetic")
# The camera level with the CT's top face (z = 160.5 mm): that face is seen edge-on and the rays
# near the image's horizon graze it, the case where a naive slab test drops or doubles pixels.
vr_add_golden(ch01_ct_face_grazing PROGRAM ch01_rays_and_boxes
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --azimuth 35 --elevation 6.2656 --show face
  REASON "default: deterministic CPU float arithmetic")
# The camera inside the box (a 120 degree view of a corner of the "room"): marching starts at t = 0.
vr_add_golden(ch01_inside PROGRAM ch01_rays_and_boxes
  ARGS --volume aniso-sphere:16 --width 128 --height 128 --azimuth 20 --elevation 10 --distance 0.1 --fov 120 --show length
  REASON "default: deterministic CPU float arithmetic")

foreach(list_file IN LISTS golden_lists)
  include(${list_file})
endforeach()
