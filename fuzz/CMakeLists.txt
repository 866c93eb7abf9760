# libFuzzer targets, one per parser (docs/hardening.md).  Built only with -DVR_BUILD_FUZZERS=ON,
# by clang: `cmake --preset fuzz && cmake --build --preset fuzz`, or fuzz/run_all.sh.
# The preset instruments everything with -fsanitize=fuzzer-no-link,address,undefined; the targets
# alone link libFuzzer's main (-fsanitize=fuzzer).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VR_BUILD_FUZZERS needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

add_library(fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(fuzz_support PUBLIC common)
target_include_directories(fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(VR_FUZZERS fuzz_nrrd_attached fuzz_nrrd_detached fuzz_nrrd_gzip fuzz_raw_name fuzz_transfer_function)
foreach(name IN LISTS VR_FUZZERS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fuzz_support)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_nrrd_gzip PRIVATE ZLIB::ZLIB)
add_custom_target(fuzzers DEPENDS ${VR_FUZZERS})
