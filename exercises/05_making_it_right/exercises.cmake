# Chapter 05's exercises (docs/05_making_it_right.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.05.NAME (the code as it is) and exercise.05.NAME.stub (must fail).

# Exercise 4: the jitter offset of a pixel from the PCG hash, checked by the chapter's own unit
# tests (in [0, 1), deterministic, the seed matters, evenly spread, neighbours uncorrelated).
vr_add_exercise(jitter_offset FILE common/jitter.h
  GTEST ${CMAKE_SOURCE_DIR}/tests/ch05/test_jitter.cpp)

# Exercise 5: the central-difference gradient in value per mm, eq. 2, checked by the chapter's
# own unit tests (a linear field on an anisotropic grid, at the border too) and a quadratic
# field, on which a forward difference is off by one voxel's worth.
vr_add_exercise(central_difference FILE common/shading.h
  GTEST ${CMAKE_SOURCE_DIR}/tests/ch05/test_shading.cpp check_central_difference.cpp)

# Exercise 6: one entry of the pre-integration table, eq. 5-6, checked by the chapter's own unit
# tests (the diagonal is post-classification, entries against a direct integration, exact on a
# ramp aligned with the table).
vr_add_exercise(segment_integral FILE common/preintegration.h
  GTEST ${CMAKE_SOURCE_DIR}/tests/ch05/test_preintegration.cpp)
