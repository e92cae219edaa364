# The perception file for the simulator's camera with a D435's depth
# (unveil-experiment --depth-artefacts d435 --camera-stride 2): the
# segmentation of red_segmentation_sim.yaml, and the depth cleaning
# (lib/perception/depth_cleaning.h) that takes the flying pixels off the rays
# to the OOI (test/depth_artefacts_test.cc). At stride 5 the 8 mm stalk is
# 2 pixels wide, all edge, and the range test would erase it: use stride 2.
hue_low_max: 8
hue_high_min: 172
saturation_min: 120
value_min: 50
open_kernel: 1
close_kernel: 3
min_blob_area: 2
depth_edge_ratio: 0.03   # drop both sides of a depth step over 3 % of z
speckle_max_area: 4      # drop regions under 4 pixels (at the stride)
speckle_max_step: 0.02   # m: neighbours closer than this are one region
