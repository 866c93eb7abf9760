# The pieces two or more chapters share, one idea a file.
add_library(common STATIC
  camera.cpp
  cli.cpp
  frame_timer.cpp
  image.cpp
  interrupt.cpp
  phantoms.cpp
  transfer_function.cpp
  volume.cpp
  volume_file.cpp
  volume_source.cpp
)
target_include_directories(common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(common PUBLIC glm::glm CLI11::CLI11 Threads::Threads PkgConfig::OIIO
                      PRIVATE ZLIB::ZLIB)
target_compile_definitions(common PRIVATE
  VR_DEFAULT_CRANIUM="${CRANIUM_PATH}")
