add_executable(ch06_making_it_fast main.cpp)
target_link_libraries(ch06_making_it_fast PRIVATE common)
# Where the default transfer function for phantoms lives (data/tf/phantom.tf).
target_compile_definitions(ch06_making_it_fast PRIVATE VR_TF_DIR="${CMAKE_SOURCE_DIR}/data/tf")
