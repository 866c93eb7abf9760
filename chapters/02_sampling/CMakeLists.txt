add_executable(ch02_sampling main.cpp)
target_link_libraries(ch02_sampling PRIVATE common)
