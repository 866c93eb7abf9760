# Chapter 03's exercises (docs/03_back_to_front.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.03.NAME (the code as it is) and exercise.03.NAME.stub (must fail).

# Exercise 4: opacity correction for the step's length (docs/03, eq. 3), checked against the
# reference values and by n thin steps letting through what one thick step does.
vr_add_exercise(opacity_correction FILE common/transfer_function.cpp
  GTEST check_opacity_correction.cpp)

# Exercise 5: the back-to-front walk with "over" (docs/03, eq. 4-5), checked by the Shepp-Logan
# phantom with data/tf/phantom.tf from close by (the phantom fills half the picture): walking
# the wrong way, "under" in place of "over", or a second multiplication by alpha all show.  At
# --step 1 (the transfer function's unit distance) eq. 3 changes no full step's opacity, so this
# check does not depend on exercise 4.
vr_add_exercise(over FILE chapters/03_back_to_front/main.cpp
  PROGRAM ch03_back_to_front GOLDEN over.png
  ARGS --volume shepp-logan:96 --width 96 --height 96 --azimuth 30 --elevation 30 --distance 0.55
       --step 1 --tf ${CMAKE_SOURCE_DIR}/data/tf/phantom.tf
  REASON "default: deterministic CPU float arithmetic")
