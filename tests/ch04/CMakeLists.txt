# Chapter 04 (docs/04_front_to_back.md): front to back == back to front; the termination bound.
# The order and termination tests run the chapters' own loops: stability cases as well (the
# suite's CompositingOrder and EarlyTerminationBound check the same on random rays).
vr_add_gtest(test_ch04_front_to_back LABEL "unit;ch04"
  STABILITY "Ch04Order.*:Ch04Termination.EveryPixelWithinEpsilonTimesTheBrightestColour"
  SOURCES test_ch04_front_to_back.cpp)
target_compile_definitions(test_ch04_front_to_back PRIVATE
  CH04_PROGRAM="$<TARGET_FILE:ch04_front_to_back>"
  CH03_PROGRAM="$<TARGET_FILE:ch03_back_to_front>"
  VR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_ch04_front_to_back ch04_front_to_back ch03_back_to_front)
