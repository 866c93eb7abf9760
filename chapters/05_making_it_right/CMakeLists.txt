add_executable(ch05_making_it_right main.cpp)
target_link_libraries(ch05_making_it_right PRIVATE common)
# Where the default transfer function for phantoms lives (data/tf/phantom.tf).
target_compile_definitions(ch05_making_it_right PRIVATE VR_TF_DIR="${CMAKE_SOURCE_DIR}/data/tf")
