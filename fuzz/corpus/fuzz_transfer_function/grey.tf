unit_distance_mm 1
opacity 0 1
colour    0 0 0 0
colour 2000 1 1 1
