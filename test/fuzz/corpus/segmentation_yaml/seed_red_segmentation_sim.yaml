# Red segmentation for the simulator's camera, which renders every 5th pixel
# (256x144): at that resolution the 8 mm stalk is 2 pixels wide at 0.7 m, so the
# opening of the full-resolution defaults would erase it. No opening, a light
# closing, and blobs of 2 pixels kept (one 256x144 pixel is 25 full-resolution pixels).
hue_low_max: 8
hue_high_min: 172
saturation_min: 120
value_min: 50
open_kernel: 1
close_kernel: 3
min_blob_area: 2
