# hand-eye pairs (lib/calibration/hand_eye_file.h): unveil-handeye --pairs /tmp/unveil_write_seeds/pairs.yaml
intrinsics: {fx: 910, fy: 910, cx: 640, cy: 360}
board: {inner_corners: [9, 6], square: 0.02}
poses:
  - {joints: [-183.34649444186343, -108.8619810748564, 137.50987083139756, -131.78029288008932, -57.29577951308232, -51.56620156177409], image: "view_0.png"}
  - {joints: [-177.6169164905552, -108.8619810748564, 137.50987083139756, -131.78029288008932, -57.29577951308232, -51.56620156177409], image: "view_1.png"}
  - {flange: {position: [0.300000, 0.200000, 0.400000], rpy: [178.0000, 12.5000, -31.0000]}, image: "view_2.png"}
