add_executable(ch03_back_to_front main.cpp)
target_link_libraries(ch03_back_to_front PRIVATE common)
# Where the default transfer function for phantoms lives (data/tf/phantom.tf).
target_compile_definitions(ch03_back_to_front PRIVATE VR_TF_DIR="${CMAKE_SOURCE_DIR}/data/tf")
