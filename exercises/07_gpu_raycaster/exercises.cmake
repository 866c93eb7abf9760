# Chapter 07's exercises (docs/07_gpu_raycaster.md, "Exercises"; exercises/CMakeLists.txt).
# Each gives exercise.07.NAME (the code as it is) and exercise.07.NAME.stub (must fail).  Both are
# in shaders/07_raycast.frag: the program stays ch07_gpu_raycaster, and the stub's test points
# VR_SHADER_DIR at a folder with the stubbed shader.  Rendered by llvmpipe through OSMesa, as the
# chapter's goldens (tests/golden/ch07.cmake), on a small phantom.
set(ch07_exercise_reason "default: llvmpipe is deterministic; the margin covers another LLVM/CPU rounding a few pixels")

# Exercise 4: the texture coordinate of a voxel position, eq. 1.  Checked by the MIP of the box
# phantom, which reads the volume but not the compositing loop of exercise 5; the stub, the
# naive p / N, moves the box by half a voxel (6.7 mm at box:16) along each axis.
vr_add_exercise(texel_centre FILE shaders/07_raycast.frag
  PROGRAM ch07_gpu_raycaster GOLDEN texel_centre.png
  ARGS --volume box:16 --width 96 --height 96 --azimuth 37 --elevation -23 --ray max
  ENVIRONMENT VR_EXPECT_RENDERER=llvmpipe
  REASON "${ch07_exercise_reason}")

# Exercise 5: chapter 04's front-to-back step in GLSL: sample, map to HU, classify, "under",
# early ray termination.  On a small int16 head made at build time (make_head.py; GL_R16, so a
# loop that forgets value_scale and value_offset shows), ct-bone, and --ert 0.1 so that a loop
# without termination differs from the golden (at the default 1/512 it would be within half an
# 8-bit level of it).  Uses the texture coordinate of exercise 4.
set(ch07_head ${CMAKE_CURRENT_BINARY_DIR}/ex07_head_int16.nrrd)
add_custom_command(OUTPUT ${ch07_head}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_LIST_DIR}/make_head.py ${ch07_head}
  DEPENDS ${CMAKE_CURRENT_LIST_DIR}/make_head.py
  COMMENT "exercise 07.front_to_back: the int16 head" VERBATIM)
add_custom_target(ex07_head_volume ALL DEPENDS ${ch07_head})
vr_add_exercise(front_to_back FILE shaders/07_raycast.frag
  PROGRAM ch07_gpu_raycaster GOLDEN front_to_back.png
  ARGS --volume ${ch07_head} --width 96 --height 96 --azimuth 25 --elevation 10 --ert 0.1
  ENVIRONMENT VR_EXPECT_RENDERER=llvmpipe
  REASON "${ch07_exercise_reason}")
add_dependencies(ex07_front_to_back_stub ex07_head_volume)
