# Chapter 04's exercises (docs/04_front_to_back.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.04.NAME (the code as it is) and exercise.04.NAME.stub (must fail).
# Both are checked on Marschner-Lobb with data/tf/phantom.tf: a glowing cube whose values at the
# far faces are visible, so that the residual step's opacity shows in the picture.

# Exercise 4: front-to-back "under" (docs/04, eq. 2), without termination (--ert 0), so it is
# checked on its own: "over" in this order, or a residual step given a full step's opacity, show.
vr_add_exercise(under FILE chapters/04_front_to_back/main.cpp
  PROGRAM ch04_front_to_back GOLDEN under.png
  ARGS --volume marschner-lobb:41 --width 96 --height 96 --azimuth 30 --elevation 30
       --tf ${CMAKE_SOURCE_DIR}/data/tf/phantom.tf --ert 0
  REASON "default: deterministic CPU float arithmetic")

# Exercise 5: early ray termination (docs/04, eq. 5) at epsilon 0.1, large enough that stopping
# (half the samples) changes the picture by up to 0.1: a ray that never stops, or one that stops
# at the wrong opacity, shows.  Needs exercise 4 done.
vr_add_exercise(early_termination FILE chapters/04_front_to_back/main.cpp
  PROGRAM ch04_front_to_back GOLDEN early_termination.png
  ARGS --volume marschner-lobb:41 --width 96 --height 96 --azimuth 30 --elevation 30
       --tf ${CMAKE_SOURCE_DIR}/data/tf/phantom.tf --ert 0.1
  REASON "default: deterministic CPU float arithmetic")
