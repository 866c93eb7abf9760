# Chapter 07 (docs/07_gpu_raycaster.md): the GL conventions one by one, and the GPU images against
# the CPU chapters'.  Label gl: every test here needs an OSMesa (llvmpipe) context and fails, never
# skips, without one.
# The GL path's stability cases (ctest -L stability; docs/05, "The stability suite"): most measure
# the naive way failing and the chapter's way holding in one test; the size limit and the
# renderer check show the failure the chapter turns into a message or an error.
set(gl_texture_pitfalls
  GlTest.IntegerTextureWithLinearFilterIsIncompleteAndSamplesBlack
  GlTest.HalfFloatTextureRoundsHounsfieldUnitsAndR16KeepsThem
  GlTest.UnpackAlignmentOneKeepsOddRowsInPlace
  GlTest.TexelCentresGiveTheCpuSamplersValues
  GlTest.TransferTextureInterpolatesLikeTheTable
  GlTest.OverTheSizeLimitIsAnErrorUnlessDownsampled)
list(JOIN gl_texture_pitfalls ":" gl_texture_pitfalls)
vr_add_gtest(test_gl_textures LABEL gl STABILITY "${gl_texture_pitfalls}" SOURCES test_gl_textures.cpp LIBS ch07_gl)

set(gl_raycaster_pitfalls
  Ch07.NaiveTexelCentresFailTheBound
  Ch07.NaiveJitterAndShadingFailTheBound
  Ch07.JitterTurnsWoodGrainIntoNoise
  Ch07.PreIntegrationHoldsABoxTransferFunctionAtABigStep
  Ch07.AVolumeOverTheTextureLimitIsDownsampledWithAMessage
  Ch07.AnUnexpectedRendererIsAnError)
list(JOIN gl_raycaster_pitfalls ":" gl_raycaster_pitfalls)
vr_add_gtest(test_gl_raycaster LABEL gl STABILITY "${gl_raycaster_pitfalls}" SOURCES test_gl_raycaster.cpp)
target_compile_definitions(test_gl_raycaster PRIVATE
  CH07_PROGRAM="$<TARGET_FILE:ch07_gpu_raycaster>"
  CH02_PROGRAM="$<TARGET_FILE:ch02_sampling>"
  VR_SHADER_SOURCE_DIR="${CMAKE_SOURCE_DIR}/shaders"
  VR_TF_DIR="${CMAKE_SOURCE_DIR}/data/tf")
add_dependencies(test_gl_raycaster ch07_gpu_raycaster ch02_sampling)
# Chapter 05's options (--jitter, --shade, --preintegrate) are compared with chapter 05 itself.
target_compile_definitions(test_gl_raycaster PRIVATE CH05_PROGRAM="$<TARGET_FILE:ch05_making_it_right>")
add_dependencies(test_gl_raycaster ch05_making_it_right)
if(TARGET ch04_front_to_back)
  target_compile_definitions(test_gl_raycaster PRIVATE CH04_PROGRAM="$<TARGET_FILE:ch04_front_to_back>")
  add_dependencies(test_gl_raycaster ch04_front_to_back)
endif()
