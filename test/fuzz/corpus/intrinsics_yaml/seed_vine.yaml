fx: 455
fy: 455
cx: 320
cy: 180
depth_scale: 0.001
