# bone_shell.tf: a thin shell at the bone surface, for docs/05's pre-integration pictures.
# Opaque only between 300 and 360 HU: the value crosses that band within about a millimetre at
# the skull's surface, so a sampled (post-classified) ray at a few millimetres' step mostly
# misses it; a pre-integrated one sees it from any step.
unit_distance_mm 1
opacity -1024 0
opacity   290 0
opacity   300 0.9
opacity   360 0.9
opacity   370 0
opacity  3071 0
colour  -1024 0.9 0.8 0.6
colour   3071 0.9 0.8 0.6
