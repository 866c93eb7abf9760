# Classroom exercises (exercises/README.md, docs/teachers.md): ctest -L exercise, or -L exercise-NN.
#
# Each exercise is a region of a source file between // [exercise:NAME] and // [/exercise:NAME],
# and a check.  Every exercise gives two tests, so no check can be vacuous:
#   exercise.NN.NAME        the check on the file as it is: the solution here, the student's work
#                           in a student version (exercises/make_student_version.sh);
#   exercise.NN.NAME.stub   the same check on the generated stub, which must FAIL it (the test
#                           passes only when the check itself reports a failure, not a crash).
# The stub targets build with the rest, so a stub that stops compiling breaks the build at once
# (a shader's stub is compiled by the GL driver when its test runs: one that does not compile
# makes the program fail, not the picture, and so fails exercise.NN.NAME.stub).

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(VR_EXERCISE_TOOL ${CMAKE_CURRENT_SOURCE_DIR}/exercise.py)
set(VR_EXERCISE_OUT ${CMAKE_BINARY_DIR}/exercise_out)
# A stub leaves parameters and locals unused on purpose; the solution builds with every warning.
set(VR_STUB_WARNINGS -Wno-unused-parameter -Wno-unused-variable -Wno-unused-but-set-variable
                     -Wno-unused-function -Wno-unused-const-variable)

# How a stub replaces its FILE in target TGT: a header by the include path, a .cpp by its object
# (linked before the common library, whose object for that file is then never pulled in).
function(_vr_exercise_use_stub tgt stub is_main)
  get_filename_component(stub_dir ${stub} DIRECTORY)
  if(stub MATCHES "\\.h$")
    target_include_directories(${tgt} BEFORE PRIVATE ${stub_dir})
    target_sources(${tgt} PRIVATE ${stub})
  elseif(NOT is_main)
    target_sources(${tgt} PRIVATE ${stub})
  endif()
  target_compile_options(${tgt} PRIVATE ${VR_STUB_WARNINGS})
endfunction()

# vr_add_exercise(NAME FILE path/from/repo/root
#                 GTEST checker.cpp ... [LIBS lib ...]                 a GoogleTest checks it, or
#                 GOLDEN image.png PROGRAM chNN_target ARGS ... REASON "..."   a golden image does
#                 [FAIL f] [FAILPERCENT p] [HARDFAIL h] [ENVIRONMENT VAR=value ...])
# FILE: a header in common/ (the stub shadows it on the include path), a .cpp in common/ (the
# stub's object replaces the library's), a chapter's main.cpp (GOLDEN only: the program is
# rebuilt from the stub), or a shader in shaders/ (GOLDEN only: the program is the same, and
# reads the stub and copies of the other shaders from the stub's folder through VR_SHADER_DIR).
# GTEST and GOLDEN paths are relative to the calling exercises.cmake; ENVIRONMENT is set for
# both tests.
function(vr_add_exercise name)
  cmake_parse_arguments(ARG "" "FILE;GOLDEN;PROGRAM;REASON;FAIL;FAILPERCENT;HARDFAIL" "GTEST;ARGS;LIBS;ENVIRONMENT" ${ARGN})
  get_filename_component(chapter_folder ${CMAKE_CURRENT_LIST_DIR} NAME)
  string(SUBSTRING ${chapter_folder} 0 2 chapter)
  set(id ${chapter}.${name})
  set(target ex${chapter}_${name})
  set(labels "exercise;exercise-${chapter}")
  if(NOT ARG_FILE OR NOT EXISTS ${CMAKE_SOURCE_DIR}/${ARG_FILE})
    message(FATAL_ERROR "exercise ${id}: FILE '${ARG_FILE}' is not a file of the repository")
  endif()
  if((ARG_GTEST AND ARG_GOLDEN) OR (NOT ARG_GTEST AND NOT ARG_GOLDEN))
    message(FATAL_ERROR "exercise ${id}: give GTEST sources or a GOLDEN image, one of them")
  endif()

  # The student's version of FILE, regenerated whenever FILE or the tool changes.
  get_filename_component(file_name ${ARG_FILE} NAME)
  set(stub_dir ${CMAKE_CURRENT_BINARY_DIR}/stub_${chapter}_${name})
  set(stub ${stub_dir}/${file_name})
  add_custom_command(OUTPUT ${stub}
    COMMAND Python3::Interpreter ${VR_EXERCISE_TOOL} stub --file ${CMAKE_SOURCE_DIR}/${ARG_FILE}
            --name ${name} --chapter ${chapter} --out ${stub}
    DEPENDS ${CMAKE_SOURCE_DIR}/${ARG_FILE} ${VR_EXERCISE_TOOL}
    COMMENT "exercise ${id}: the student's version of ${ARG_FILE}" VERBATIM)
  set(is_main FALSE)
  set(is_shader FALSE)
  if(ARG_FILE MATCHES "^chapters/[^/]+/main\\.cpp$")
    set(is_main TRUE)
  elseif(ARG_FILE MATCHES "^shaders/[^/]+\\.(vert|frag)$")
    set(is_shader TRUE)
  elseif(NOT ARG_FILE MATCHES "^common/")
    message(FATAL_ERROR "exercise ${id}: FILE must be in common/, a chapter's main.cpp or a shader in shaders/")
  endif()

  if(ARG_GTEST)
    if(is_main OR is_shader)
      message(FATAL_ERROR "exercise ${id}: an exercise in main.cpp or a shader is checked by a GOLDEN, not a GTEST")
    endif()
    set(checker_sources "")
    foreach(source IN LISTS ARG_GTEST)
      get_filename_component(source ${source} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_LIST_DIR})
      list(APPEND checker_sources ${source})
    endforeach()
    foreach(variant solution stub)
      set(tgt ${target})
      if(variant STREQUAL "stub")
        set(tgt ${target}_stub)
      endif()
      add_executable(${tgt} ${checker_sources})
      target_link_libraries(${tgt} PRIVATE test_support common GTest::gtest_main ${ARG_LIBS})
      target_compile_definitions(${tgt} PRIVATE VR_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
                                 VR_CRANIUM_PATH="${CRANIUM_PATH}" VR_BINARY_DIR="${CMAKE_BINARY_DIR}")
      if(variant STREQUAL "stub")
        _vr_exercise_use_stub(${tgt} ${stub} ${is_main})
      endif()
    endforeach()
    add_test(NAME exercise.${id} COMMAND ${target} --gtest_brief=1)
    add_test(NAME exercise.${id}.stub COMMAND ${target}_stub --gtest_brief=1)
    set_tests_properties(exercise.${id}.stub PROPERTIES PASS_REGULAR_EXPRESSION "\\[  FAILED  \\]")
    set(solution_environment ${ARG_ENVIRONMENT})
    set(stub_environment ${ARG_ENVIRONMENT})
    add_custom_target(exercise-${chapter}-${name} DEPENDS ${target} ${target}_stub)
  else()
    if(NOT ARG_PROGRAM OR NOT TARGET ${ARG_PROGRAM})
      message(FATAL_ERROR "exercise ${id}: PROGRAM '${ARG_PROGRAM}' is not a chapter target")
    endif()
    if(NOT ARG_REASON)
      message(FATAL_ERROR "exercise ${id}: give the REASON for the golden's tolerance")
    endif()
    foreach(v FAIL FAILPERCENT HARDFAIL)
      if(NOT ARG_${v})
        set(ARG_${v} ${VR_EXERCISE_DEFAULT_${v}})
      endif()
    endforeach()
    set(solution_environment ${ARG_ENVIRONMENT})
    set(stub_environment VR_UPDATE_GOLDENS=0 ${ARG_ENVIRONMENT})
    set(stub_program ${target}_stub)
    if(is_shader)
      # The same program, reading its shaders from the stub's folder: the stub, and a copy of
      # each other file of FILE's folder.  The solution's test reads the repository's shaders.
      get_filename_component(shader_dir ${CMAKE_SOURCE_DIR}/${ARG_FILE} DIRECTORY)
      file(GLOB shader_files CONFIGURE_DEPENDS "${shader_dir}/*")
      set(copies "")
      foreach(source IN LISTS shader_files)
        get_filename_component(source_name ${source} NAME)
        if(NOT source_name STREQUAL file_name)
          add_custom_command(OUTPUT ${stub_dir}/${source_name}
            COMMAND ${CMAKE_COMMAND} -E copy ${source} ${stub_dir}/${source_name}
            DEPENDS ${source} VERBATIM)
          list(APPEND copies ${stub_dir}/${source_name})
        endif()
      endforeach()
      add_custom_target(${target}_stub ALL DEPENDS ${stub} ${copies})
      set(stub_program ${ARG_PROGRAM})
      list(APPEND solution_environment VR_SHADER_DIR=)
      list(APPEND stub_environment VR_SHADER_DIR=${stub_dir})
    else()
      # The program again, from the chapter's sources with the stub in place of FILE.
      get_target_property(program_dir ${ARG_PROGRAM} SOURCE_DIR)
      get_target_property(sources ${ARG_PROGRAM} SOURCES)
      set(program_sources "")
      foreach(source IN LISTS sources)
        get_filename_component(source ${source} ABSOLUTE BASE_DIR ${program_dir})
        list(APPEND program_sources ${source})
      endforeach()
      if(is_main)
        list(FILTER program_sources EXCLUDE REGEX "/main\\.cpp$")
        list(APPEND program_sources ${stub})
      endif()
      add_executable(${target}_stub ${program_sources})
      target_include_directories(${target}_stub PRIVATE ${program_dir}
                                 $<TARGET_PROPERTY:${ARG_PROGRAM},INCLUDE_DIRECTORIES>)
      target_compile_definitions(${target}_stub PRIVATE
                                 $<TARGET_PROPERTY:${ARG_PROGRAM},COMPILE_DEFINITIONS>)
      get_target_property(program_libraries ${ARG_PROGRAM} LINK_LIBRARIES)
      if(program_libraries)
        target_link_libraries(${target}_stub PRIVATE ${program_libraries})
      endif()
      _vr_exercise_use_stub(${target}_stub ${stub} ${is_main})
    endif()
    get_filename_component(golden ${ARG_GOLDEN} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_LIST_DIR})
    foreach(variant solution stub)
      set(test exercise.${id})
      set(program ${ARG_PROGRAM})
      if(variant STREQUAL "stub")
        set(test exercise.${id}.stub)
        set(program ${stub_program})
      endif()
      add_test(NAME ${test}
        COMMAND golden_check --golden ${golden}
          --actual ${VR_EXERCISE_OUT}/${test}.png --diff ${VR_EXERCISE_OUT}/${test}.diff.png
          --fail ${ARG_FAIL} --failpercent ${ARG_FAILPERCENT} --hardfail ${ARG_HARDFAIL}
          -- $<TARGET_FILE:${program}> ${ARG_ARGS})
    endforeach()
    # The stub never updates the golden (VR_UPDATE_GOLDENS=1 ctest -R exercise.NN.NAME$ does).
    set_tests_properties(exercise.${id}.stub PROPERTIES PASS_REGULAR_EXPRESSION "FAIL: see the actual image")
    add_custom_target(exercise-${chapter}-${name} DEPENDS ${ARG_PROGRAM} ${target}_stub golden_check)
  endif()
  set_tests_properties(exercise.${id} exercise.${id}.stub PROPERTIES LABELS "${labels}")
  if(solution_environment)
    set_tests_properties(exercise.${id} PROPERTIES ENVIRONMENT "${solution_environment}")
  endif()
  if(stub_environment)
    set_tests_properties(exercise.${id}.stub PROPERTIES ENVIRONMENT "${stub_environment}")
  endif()
endfunction()

# The goldens' default tolerance (tests/golden/goldens.cmake): 1/255 on more than 0.02% of the
# pixels, or 3/255 anywhere.
set(VR_EXERCISE_DEFAULT_FAIL 0.004)
set(VR_EXERCISE_DEFAULT_FAILPERCENT 0.02)
set(VR_EXERCISE_DEFAULT_HARDFAIL 0.012)

# Each chapter's exercises: exercises/NN_name/exercises.cmake, in chapter order.
file(GLOB exercise_lists "${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*/exercises.cmake")
list(SORT exercise_lists)
foreach(list_file IN LISTS exercise_lists)
  include(${list_file})
endforeach()

# The student version of every chapter with exercises: stubs in place, nothing else changed, and
# the pages (which quote exercise regions) show the stub, not the solution.
foreach(list_file IN LISTS exercise_lists)
  get_filename_component(chapter_folder ${list_file} DIRECTORY)
  get_filename_component(chapter_folder ${chapter_folder} NAME)
  string(SUBSTRING ${chapter_folder} 0 2 chapter)
  add_test(NAME exercise.${chapter}.student_version
    COMMAND Python3::Interpreter ${VR_EXERCISE_TOOL} self-test --chapter ${chapter})
  set_tests_properties(exercise.${chapter}.student_version PROPERTIES LABELS "exercise;exercise-${chapter}")
endforeach()
