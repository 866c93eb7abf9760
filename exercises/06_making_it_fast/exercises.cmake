# Chapter 06's exercises (docs/06_making_it_fast.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.06.NAME (the code as it is) and exercise.06.NAME.stub (must fail).

# Exercise 5: which macro cells a composite ray must sample (eq. 1), checked by the chapter's own
# unit tests: an invisible cell must look up zero everywhere in its footprint, and a cell of air
# must be invisible (marking every cell visible keeps the picture and skips nothing).
vr_add_exercise(visible_cells FILE common/macro_cells.h
  GTEST ${CMAKE_SOURCE_DIR}/tests/ch06/test_macro_cells.cpp)

# Exercise 6: the chessboard distance to the nearest cell to sample, for leaping (eq. 3), checked
# against a brute-force distance and by the images with leaping, bit for bit.
vr_add_exercise(chessboard_distance FILE common/macro_cells.h
  GTEST ${CMAKE_SOURCE_DIR}/tests/ch06/test_macro_cells.cpp)
