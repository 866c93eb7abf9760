# ---- chapter 04: front-to-back compositing, early ray termination (docs/04_front_to_back.md) ---
# The benchmark's composite scene, front to back with the default termination (epsilon 1/512):
# the same picture as chapter 03's within half an 8-bit level (docs/04, eq. 5).
vr_add_golden(ch04_ct_bone PROGRAM ch04_front_to_back
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --tf ct-bone
  REASON "default: deterministic CPU float arithmetic")
# From the side and above: the rays that termination cuts short run through more bone.
vr_add_golden(ch04_ct_bone_side PROGRAM ch04_front_to_back
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --tf ct-bone --azimuth 60 --elevation 25
  REASON "default: deterministic CPU float arithmetic")

# Chapter 04 against chapter 03's golden (never updated from here: VR_UPDATE_GOLDENS is cleared).
# With --ert 0 the two differ by float rounding only (~1e-6); with the default epsilon by at most
# epsilon * c_max = 1/512 < one 8-bit level, which the default tolerance (1/255 per pixel) holds.
foreach(ert IN ITEMS 0 0.001953125)
  add_test(NAME golden.ch04_matches_ch03_ert${ert}
    COMMAND golden_check
      --golden ${VR_GOLDEN_DIR}/ch03_ct_bone.png
      --actual ${VR_GOLDEN_OUT}/ch04_matches_ch03_ert${ert}.actual.png
      --diff ${VR_GOLDEN_OUT}/ch04_matches_ch03_ert${ert}.diff.png
      --fail 0.004 --failpercent 0.02 --hardfail 0.012
      -- $<TARGET_FILE:ch04_front_to_back> --volume ${CRANIUM_PATH} --width 256 --height 256 --tf ct-bone --ert ${ert})
  set_tests_properties(golden.ch04_matches_ch03_ert${ert} PROPERTIES LABELS "golden" ENVIRONMENT "VR_UPDATE_GOLDENS=0")
endforeach()
