# Chapter 02's exercises (docs/02_sampling.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.02.NAME (the code as it is) and exercise.02.NAME.stub (must fail).

# Exercise 4: the residual step at the end of every ray (docs/02, eq. 1): its length, its
# midpoint, no extra sample when the steps fit, checked on march() directly.
vr_add_exercise(residual_step FILE common/ray_march.h
  GTEST check_residual_step.cpp)

# Exercise 5: the average ray function (docs/02, eq. 5), checked by the X-ray-like picture of
# Marschner-Lobb, whose values at the box's faces are far from 0: a residual step weighted as a
# full one, a mean of the samples, or one sample at the ray's middle all change many pixels.
vr_add_exercise(average FILE chapters/02_sampling/main.cpp
  PROGRAM ch02_sampling GOLDEN average.png
  ARGS --volume marschner-lobb:41 --width 96 --height 96 --azimuth 60 --elevation 20 --ray average --window 0,1
  REASON "default: deterministic CPU float arithmetic")
