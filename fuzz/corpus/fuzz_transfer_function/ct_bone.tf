# ct-bone
unit_distance_mm 1
opacity -1024 0
opacity   150 0
opacity  1500 0.8
opacity  3071 0.8
colour -1024 0    0    0
colour   150 0.55 0.25 0.15
colour   400 0.88 0.60 0.29
colour  1500 1    0.98 0.90
colour  3071 1    1    1
