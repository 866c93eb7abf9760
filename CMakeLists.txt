# Volume rendering, step by step: one executable per chapter on a small common library.
cmake_minimum_required(VERSION 3.25)
project(volume_rendering_step_by_step LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings on everywhere.  Never -ffast-math: the slab test (common/ray_box.h) relies on IEEE
# infinities and NaN, and -ffinite-math-only would let the compiler delete those checks.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -fno-fast-math)

# ---- dependencies (Debian 12 packages; see scripts/setup.sh) ------------------------------------
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)          # libglm-dev
find_package(CLI11 REQUIRED)        # libcli11-dev
find_package(GTest REQUIRED)        # libgtest-dev
find_package(ZLIB REQUIRED)         # zlib1g-dev (gzip-encoded NRRD)
find_package(Threads REQUIRED)
find_package(glfw3 REQUIRED)        # libglfw3-dev (chapter 07 --window)
# Debian 12's OpenImageIOConfig.cmake lists /usr/include/opencv4 in its interface, which breaks
# configuration unless OpenCV's headers are installed.  Its pkg-config file is correct: use it.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)   # libosmesa6-dev (chapter 07)

# The CT (not committed): data/get_cranium.sh writes it; tests and scripts find it here.
set(CRANIUM_PATH "${CMAKE_SOURCE_DIR}/data/cranium/cranium.nhdr" CACHE FILEPATH "the CT volume")

enable_testing()

add_subdirectory(common)

# Every chapter folder chapters/NN_name holds one program, target chNN_name.
file(GLOB chapter_dirs LIST_DIRECTORIES true "${CMAKE_SOURCE_DIR}/chapters/[0-9][0-9]_*")
list(SORT chapter_dirs)
foreach(dir IN LISTS chapter_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()

add_subdirectory(tests)

# Classroom exercises (exercises/, docs/teachers.md): each stub must fail its check, each solution pass.
option(VR_EXERCISES "build the classroom exercises' checks (ctest -L exercise)" ON)
if(VR_EXERCISES)
  add_subdirectory(exercises)
endif()

# libFuzzer targets for the file parsers (fuzz/, docs/hardening.md); clang only: the fuzz preset.
option(VR_BUILD_FUZZERS "build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(VR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
