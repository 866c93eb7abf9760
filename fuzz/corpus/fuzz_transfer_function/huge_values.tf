opacity -3e38 0
opacity 3e38 1
colour -3e38 0 0 0
colour 3e38 1 1 1
