add_executable(ch04_front_to_back main.cpp)
target_link_libraries(ch04_front_to_back PRIVATE common)
# Where the default transfer function for phantoms lives (data/tf/phantom.tf).
target_compile_definitions(ch04_front_to_back PRIVATE VR_TF_DIR="${CMAKE_SOURCE_DIR}/data/tf")
