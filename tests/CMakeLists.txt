# Tests, by kind (ctest -L unit | golden | stability | gl | exercise ...).

# Ground truth the tests share: exact ray functionals of the analytic phantoms.
add_library(test_support STATIC support/ground_truth.cpp)
target_include_directories(test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(test_support PUBLIC common)

include(GoogleTest)
# vr_add_gtest(NAME LABEL label SOURCES a.cpp ... [LIBS lib ...])
function(vr_add_gtest name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE test_support common GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    VR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    VR_CRANIUM_PATH="${CRANIUM_PATH}"
    VR_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # NO_PRETTY_VALUES: a parameterised test is named by its own name (Stability.FixHolds/SlabEdgeCases),
  # without gtest's "# GetParam() = ..." appended, which would put heap addresses into test names.
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABEL}" DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
endfunction()

vr_add_gtest(test_volume_file LABEL unit SOURCES test_volume_file.cpp LIBS ZLIB::ZLIB)
vr_add_gtest(test_phantoms LABEL unit SOURCES test_phantoms.cpp)
vr_add_gtest(test_ray_box LABEL unit SOURCES test_ray_box.cpp)
vr_add_gtest(test_camera_image LABEL unit SOURCES test_camera_image.cpp)

vr_add_gtest(test_transfer_function LABEL unit SOURCES test_transfer_function.cpp)

# Golden images: every golden, its command, tolerance and reason, in tests/golden/ (one
# reviewed place: goldens.cmake and the chNN.cmake files it includes).
include(${CMAKE_CURRENT_SOURCE_DIR}/golden/goldens.cmake)

# Tests of later chapters and topics live in their own folders (tests/ch02/, tests/gl/, ...).
file(GLOB test_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT test_dirs)
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
