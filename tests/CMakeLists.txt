# Tests, by kind (ctest -L unit | golden | stability | gl | exercise ...).

# Ground truth the tests share: exact ray functionals of the analytic phantoms.
add_library(test_support STATIC support/ground_truth.cpp)
target_include_directories(test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(test_support PUBLIC common)

include(GoogleTest)
# vr_add_gtest(NAME LABEL label... SOURCES a.cpp ... [LIBS lib ...] [STABILITY "Suite.Test:Suite.*"])
# LABEL: one or more labels.  STABILITY: a gtest filter (positive patterns only) of this
# executable's tests that are stability cases as well (each shows a naive method failing where
# the project's holds): they get the label stability beside LABEL, so that ctest -L stability runs
# every pitfall, the GL path's included.  A pattern that names no test makes the test
# NAME.stability_filter_is_stale fail, saying which.
function(vr_add_gtest name)
  cmake_parse_arguments(ARG "" "STABILITY" "LABEL;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE test_support common GTest::gtest_main ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    VR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    VR_CRANIUM_PATH="${CRANIUM_PATH}"
    VR_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # NO_PRETTY_VALUES: a parameterised test is named by its own name (Stability.FixHolds/SlabEdgeCases),
  # without gtest's "# GetParam() = ..." appended, which would put heap addresses into test names.
  # The labels are set by a script of our own that ctest reads after the discovered tests: passed
  # through gtest_discover_tests' PROPERTIES, a list of labels ("unit;ch04") kept only its first.
  set(script "")
  if(ARG_STABILITY)
    if(ARG_STABILITY MATCHES "-")
      message(FATAL_ERROR "vr_add_gtest(${name}): STABILITY takes positive patterns only: ${ARG_STABILITY}")
    endif()
    gtest_discover_tests(${name} TEST_FILTER "${ARG_STABILITY}" TEST_LIST ${name}_stability_tests
      DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
    gtest_discover_tests(${name} TEST_FILTER "-${ARG_STABILITY}" TEST_LIST ${name}_other_tests
      DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
    string(APPEND script
      "if(DEFINED ${name}_stability_tests)\n"
      "  if(${name}_stability_tests)\n"
      "    set_tests_properties(\${${name}_stability_tests} PROPERTIES LABELS \"${ARG_LABEL};stability\")\n"
      "  endif()\n"
      "  set(stale \"\")\n")
    string(REPLACE ":" ";" patterns "${ARG_STABILITY}")
    foreach(pattern IN LISTS patterns)
      string(REPLACE "." "[.]" regex "${pattern}")
      string(REPLACE "*" ".*" regex "${regex}")
      string(APPEND script
        "  set(found FALSE)\n"
        "  foreach(test IN LISTS ${name}_stability_tests)\n"
        "    if(test MATCHES \"^${regex}$\")\n"
        "      set(found TRUE)\n"
        "    endif()\n"
        "  endforeach()\n"
        "  if(NOT found)\n"
        "    list(APPEND stale \"${pattern}\")\n"
        "  endif()\n")
    endforeach()
    string(APPEND script
      "  if(stale)\n"
      "    add_test(${name}.stability_filter_is_stale sh -c \"echo 'STABILITY of ${name} (tests/*/CMakeLists.txt) names no test: \${stale}'; exit 1\")\n"
      "    set_tests_properties(${name}.stability_filter_is_stale PROPERTIES LABELS \"${ARG_LABEL};stability\")\n"
      "  endif()\n"
      "endif()\n")
  else()
    gtest_discover_tests(${name} TEST_LIST ${name}_other_tests DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
  endif()
  string(APPEND script
    "if(DEFINED ${name}_other_tests)\n"
    "  if(${name}_other_tests)\n"
    "    set_tests_properties(\${${name}_other_tests} PROPERTIES LABELS \"${ARG_LABEL}\")\n"
    "  endif()\n"
    "else()   # not built: the placeholder test that says so\n"
    "  set_tests_properties(${name}_NOT_BUILT PROPERTIES LABELS \"${ARG_LABEL}\")\n"
    "endif()\n")
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_script}" "${script}")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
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
