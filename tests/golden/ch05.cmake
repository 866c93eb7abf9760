# ---- chapter 05: jitter, shading, pre-integration (docs/05_making_it_right.md) -----------------
# Jitter is a hash of the pixel (common/jitter.h), never of time: the image is the same on every
# run and for any thread count, so these goldens keep the default tolerance.
# A coarse step (2.5 mm) with jitter: the wood-grain rings of --jitter off become fine noise.
vr_add_golden(ch05_ct_jitter PROGRAM ch05_making_it_right
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --azimuth 30 --elevation 15 --step 2.5 --jitter on
  REASON "default: deterministic CPU float arithmetic; the jitter is a pixel hash")
# Blinn-Phong with a headlight on the central-difference gradient, at the default step.
vr_add_golden(ch05_ct_shade PROGRAM ch05_making_it_right
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --azimuth 30 --elevation 15 --shade
  REASON "default: deterministic CPU float arithmetic; the jitter is a pixel hash")
# A thin shell transfer function (300..360 HU) at a 3 mm step, pre-integrated: the skull is
# whole where post-classification at that step shows scattered fragments (docs/05).
vr_add_golden(ch05_ct_preintegrate PROGRAM ch05_making_it_right
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --azimuth 30 --elevation 15
       --tf ${CMAKE_SOURCE_DIR}/chapters/05_making_it_right/bone_shell.tf --step 3 --jitter off --preintegrate
  REASON "default: deterministic CPU float arithmetic")

# --jitter off is chapter 04 bit for bit: against chapter 04's golden (never updated from here).
add_test(NAME golden.ch05_jitter_off_matches_ch04
  COMMAND golden_check
    --golden ${VR_GOLDEN_DIR}/ch04_ct_bone.png
    --actual ${VR_GOLDEN_OUT}/ch05_jitter_off_matches_ch04.actual.png
    --diff ${VR_GOLDEN_OUT}/ch05_jitter_off_matches_ch04.diff.png
    --fail 0.004 --failpercent 0.02 --hardfail 0.012
    -- $<TARGET_FILE:ch05_making_it_right> --volume ${CRANIUM_PATH} --width 256 --height 256 --tf ct-bone --jitter off)
set_tests_properties(golden.ch05_jitter_off_matches_ch04 PROPERTIES LABELS "golden" ENVIRONMENT "VR_UPDATE_GOLDENS=0")
