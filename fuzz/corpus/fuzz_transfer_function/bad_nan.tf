opacity nan 1
colour 0 1 1 1
