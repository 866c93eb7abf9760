# The sweep's transfer function for shepp-logan (bench/sweep.py): the phantom's four values
# 0 (air, ventricles), 0.2 (brain), 0.3 (the small ellipsoids), 1.0 (skull), each translucent.
unit_distance_mm 1
opacity 0    0
opacity 0.2  0.004
opacity 0.3  0.06
opacity 1.0  0.03
colour  0    0    0    0
colour  0.2  0.35 0.45 0.65
colour  0.3  1.0  0.6  0.15
colour  1.0  0.95 0.95 0.9
