alpha 0 1
