image_width: 64
image_height: 48
camera_matrix:
  data: [100, 0, 31.5, 0, 100
