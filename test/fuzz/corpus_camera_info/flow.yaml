%YAML:1.0
---
width: 64
height: 48
K: [100.0, 0, 31.5,
    0, 100.0, 23.5, 0, 0, 1]
D: [0.1, -0.2, 0, 0, 0]
distortion_model: "plumb_bob"
P: {rows: 3, cols: 4, data: [100, 0, 31.5, 0, 0, 100, 23.5, 0, 0, 0, 1, 0]}
