# ---- chapter 02: sampling along the ray, ray functions (docs/02_sampling.md) -------------------
# The benchmark's MIP: the CT from the front, window 0..2000 HU, trilinear, half-spacing steps.
vr_add_golden(ch02_ct_mip PROGRAM ch02_sampling
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --ray max
  REASON "default: deterministic CPU float arithmetic")
# The first hit of 300 HU (bone), Lambert-shaded with a headlight, from the front left.
vr_add_golden(ch02_ct_iso PROGRAM ch02_sampling
  ARGS --volume ${CRANIUM_PATH} --width 256 --height 256 --azimuth 30 --elevation 15 --ray first-hit --iso 300
  REASON "default: deterministic CPU float arithmetic")
# An X-ray-like average of the Shepp-Logan phantom, seen along z (the textbook slice orientation).
vr_add_golden(ch02_shepp_logan_average PROGRAM ch02_sampling
  ARGS --volume shepp-logan:128 --width 256 --height 256 --elevation 90 --ray average --window 0,0.35
  REASON "default: deterministic CPU float arithmetic")
