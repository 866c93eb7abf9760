# phantom.tf: the default transfer function of chapters 03-04 for the built-in phantoms
# (values in [0, 1]; docs/03_back_to_front.md).  Tuned to the modified Shepp-Logan levels
# (accuracy.md section 2): 0 outside and in the ventricles, 0.2 brain, 0.3 the small
# ellipsoids, 1.0 the skull.  Opacity is per millimetre (unit_distance_mm 1): the brain, ~150 mm
# deep, stays translucent (1 - 0.99^150 = 78%), the 0.3 features are solid within a few mm,
# and the skull, a shell 3-5 mm thick, lets most of the inside show (1 - 0.97^4 = 11%).
unit_distance_mm 1
opacity 0.00 0
opacity 0.12 0
opacity 0.20 0.01
opacity 0.25 0.01
opacity 0.30 0.08
opacity 0.60 0.08
opacity 1.00 0.03
colour 0.00 0    0    0
colour 0.20 0.25 0.45 0.95
colour 0.30 1.00 0.55 0.15
colour 0.60 1.00 0.85 0.60
colour 1.00 1    1    1
