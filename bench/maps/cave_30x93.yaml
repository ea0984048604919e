image: cave_30x93.pgm
resolution: 0.6
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
