# ---- chapter 06: empty-space skipping, tiles (docs/06_making_it_fast.md) -----------------------
# Skipping never moves a sample: chapter 06's images are chapter 04's (composite) and chapter
# 02's (MIP), checked against their goldens (never updated from here: VR_UPDATE_GOLDENS is
# cleared).  Composite is bit for bit chapter 04's; MIP differs from chapter 02's only where
# chapter 02 clamps a position that rounding put a hair outside the box (linear() against
# linear_in_box()), far below the default tolerance.
function(vr_ch06_matches name golden)
  add_test(NAME golden.${name}
    COMMAND golden_check
      --golden ${VR_GOLDEN_DIR}/${golden}.png
      --actual ${VR_GOLDEN_OUT}/${name}.actual.png
      --diff ${VR_GOLDEN_OUT}/${name}.diff.png
      --fail 0.004 --failpercent 0.02 --hardfail 0.012
      -- $<TARGET_FILE:ch06_making_it_fast> --volume ${CRANIUM_PATH} --width 256 --height 256 ${ARGN})
  set_tests_properties(golden.${name} PROPERTIES LABELS "golden" ENVIRONMENT "VR_UPDATE_GOLDENS=0")
endfunction()
vr_ch06_matches(ch06_ct_bone_matches_ch04 ch04_ct_bone --tf ct-bone)
vr_ch06_matches(ch06_ct_bone_side_matches_ch04 ch04_ct_bone_side --tf ct-bone --azimuth 60 --elevation 25)
vr_ch06_matches(ch06_ct_mip_matches_ch02 ch02_ct_mip --ray max --refine-peak off)
# Its own: the MIP from the side and above, where most rays cross the skull twice and the walk
# skips everything below the maximum so far (without the peak refinement, so the same samples as
# chapter 05's).
vr_add_golden(ch06_ct_mip_side PROGRAM ch06_making_it_fast
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --ray max --azimuth 60 --elevation 25 --refine-peak off
  REASON "default: deterministic CPU float arithmetic")
# The default MIP, with the peak refined (docs/06, eq. 4): thin bright bone a little brighter and
# more even than chapter 02's at the same step.
vr_add_golden(ch06_ct_mip_refined PROGRAM ch06_making_it_fast
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --ray max --step 1.5
  REASON "default: deterministic CPU float arithmetic")
