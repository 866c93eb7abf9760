opacity 0 1 2
colour 0 1 1 1
