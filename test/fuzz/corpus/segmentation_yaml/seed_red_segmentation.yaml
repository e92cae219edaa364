# Red segmentation (lib/perception/red_segmenter.h). OpenCV HSV: hue 0..179, S and V 0..255.
hue_low_max: 8        # red band 1: hue in [0, 8]
hue_high_min: 172     # red band 2: hue in [172, 179] (180: no second band)
saturation_min: 120   # excludes pale pinks, browns of low saturation, grey
value_min: 50         # excludes near-black (shadowed) pixels
open_kernel: 3        # opening removes isolated specks (px, odd; 1 = none)
close_kernel: 5       # closing fills pinholes (px, odd; 1 = none)
min_blob_area: 30     # blobs smaller than this are dropped (px)
