# Chapter 01's exercises (docs/01_rays_and_boxes.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.01.NAME (the code as it is) and exercise.01.NAME.stub (must fail).

# Exercise 4: the slab update for one axis, eq. 1-2, checked by the chapter's own unit tests
# (every failure case of ../shared/reference/accuracy.md section 5 that applies on a CPU).
vr_add_exercise(slab_update FILE common/ray_box.h
  GTEST ${CMAKE_SOURCE_DIR}/tests/test_ray_box.cpp)

# Exercise 5: the camera's place on its orbit.
vr_add_exercise(orbit_eye FILE common/camera.cpp
  GTEST check_orbit_eye.cpp)

# Exercise 6: the face a ray enters through, checked by the --show face picture of a box phantom
# from a view where three faces, their edges and a corner are seen.
vr_add_exercise(entry_face FILE chapters/01_rays_and_boxes/main.cpp
  PROGRAM ch01_rays_and_boxes GOLDEN entry_face.png
  ARGS --volume box:8 --width 96 --height 96 --azimuth 30 --elevation 20 --show face
  REASON "default: deterministic CPU float arithmetic")
