fx: 6
fy: 6
cx: 4
cy: 3
depth_scale: 0.001
