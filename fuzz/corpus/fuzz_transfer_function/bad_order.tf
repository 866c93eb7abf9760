opacity 10 0.5
opacity 5 0.2
colour 0 1 1 1
