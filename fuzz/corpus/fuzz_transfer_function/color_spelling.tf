unit_distance_mm 0.5   # half a millimetre
color 0 1 0 0
opacity 0 0.5
opacity 0 0.7
