image_width: 320   # pixels
image_height: 240
camera_name: 'cam'
camera_matrix:
  rows: 3
  cols: 3
  data:
    - 250.5
    - 0
    - 159.5
    - 0
    - 250.5
    - 119.5
    - 0
    - 0
    - 1
distortion_model: !!str equidistant
distortion_coefficients: {rows: 1, cols: 4, data: [0, 0, 0, 0]}
