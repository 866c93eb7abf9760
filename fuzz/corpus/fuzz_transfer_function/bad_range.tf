opacity 0 1.5
colour 0 1 1 1
