# ---- chapter 07: the GPU raycaster (docs/07_gpu_raycaster.md) ----------------------------------
# Rendered by llvmpipe through OSMesa (labels golden;gl; VR_EXPECT_RENDERER=llvmpipe makes another
# renderer an error, not a silent mismatch).  llvmpipe is deterministic: each pixel is one fragment
# shader run, independent of LP_NUM_THREADS, so on the reference machine the images match exactly.
# The default margin (1/255 on 0.02% of pixels, hardfail 3/255) is for another LLVM or CPU (vector
# width, FMA contraction) moving a few pixels by one 8-bit level; the agreement with the CPU
# chapters is checked, with derived bounds, by tests/gl/test_gl_raycaster.cpp.
set(ch07_reason "default: llvmpipe is deterministic; the margin covers another LLVM/CPU rounding a few pixels")
# The benchmark's composite scene: the CT from the front, ct-bone, half-spacing steps.
vr_add_golden(ch07_ct_composite PROGRAM ch07_gpu_raycaster
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --tf ct-bone
  LABELS gl REASON "${ch07_reason}")
# The benchmark's MIP: the CT from the front, grey window 0..2000 HU.
vr_add_golden(ch07_ct_mip PROGRAM ch07_gpu_raycaster
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --ray max
  LABELS gl REASON "${ch07_reason}")
# A phantom from a view nothing was tuned on: Shepp-Logan with data/tf/phantom.tf.
vr_add_golden(ch07_shepp_logan PROGRAM ch07_gpu_raycaster
  ARGS --volume shepp-logan:128 --width 256 --height 256 --azimuth 37 --elevation -23 --tf ${CMAKE_SOURCE_DIR}/data/tf/phantom.tf
  LABELS gl REASON "${ch07_reason}")
# The camera inside the CT, a wide view: marching starts at the eye (t_near = 0).
vr_add_golden(ch07_ct_inside PROGRAM ch07_gpu_raycaster
  ARGS --volume ${CRANIUM_PATH} --width 192 --height 192 --azimuth 200 --elevation 10 --distance 0.1 --fov 100
  LABELS gl REASON "${ch07_reason}")
# Chapter 05's options on the GPU, small: the CT from the side chapter 05's goldens use.
# jitter at chapter 05's coarse 2.5 mm step (the error as fine noise, no rings);
vr_add_golden(ch07_ct_jitter PROGRAM ch07_gpu_raycaster
  ARGS --volume ${CRANIUM_PATH} --width 128 --height 128 --azimuth 30 --elevation 15 --step 2.5 --jitter on
  LABELS gl REASON "${ch07_reason}")
# shading (the skull's relief lit by the headlight, darker where it turns away);
vr_add_golden(ch07_ct_shade PROGRAM ch07_gpu_raycaster
  ARGS --volume ${CRANIUM_PATH} --width 128 --height 128 --azimuth 30 --elevation 15 --shade
  LABELS gl REASON "${ch07_reason}")
# pre-integration at a coarse 3 mm step (the whole skull, smooth, still there at that step).
vr_add_golden(ch07_ct_preintegrate PROGRAM ch07_gpu_raycaster
  ARGS --volume ${CRANIUM_PATH} --width 128 --height 128 --azimuth 30 --elevation 15 --step 3 --preintegrate
  LABELS gl REASON "${ch07_reason}")
set_tests_properties(golden.ch07_ct_composite golden.ch07_ct_mip golden.ch07_shepp_logan golden.ch07_ct_inside
  golden.ch07_ct_jitter golden.ch07_ct_shade golden.ch07_ct_preintegrate
  PROPERTIES ENVIRONMENT "VR_EXPECT_RENDERER=llvmpipe")
