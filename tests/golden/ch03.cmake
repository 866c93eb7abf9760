# ---- chapter 03: transfer function, back-to-front compositing (docs/03_back_to_front.md) -------
# The benchmark's composite scene: the CT from the front with ct-bone, half-spacing steps.
vr_add_golden(ch03_ct_bone PROGRAM ch03_back_to_front
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --tf ct-bone
  REASON "default: deterministic CPU float arithmetic")
# The Shepp-Logan phantom with data/tf/phantom.tf: translucent skull, blue brain, orange features.
vr_add_golden(ch03_shepp_logan PROGRAM ch03_back_to_front
  ARGS --volume shepp-logan:128 --width 256 --height 256 --azimuth 30 --elevation 30 --tf ${CMAKE_SOURCE_DIR}/data/tf/phantom.tf
  REASON "default: deterministic CPU float arithmetic")
