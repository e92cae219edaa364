# The paper's mock-up vine (its Fig. 3), for the closed-loop experiment (unveil-experiment).
# A grape cluster with its stalk covered by a red tube (8 mm across, 4 cm long) above it,
# a vine cane, a support wire, and leaves between the start view and the stalk: from the
# start pose only a few stalk pixels are visible. World frame: z up, metres, degrees.
# Format: sim/scene_file.h.
roi: {center: [0.600, -0.050, 0.300], radius: 0.5}   # around the cluster
robot:
  base: {position: [0, 0, 0], rpy: [0, 0, 0]}
  start_joints: [-103.419, -95.370, 96.100, -25.386, -155.383, 157.350]  # camera at (0.05, 0.35, 0.42) looking at the cluster
  safety_planes: [{point: [0, 0, 0], normal: [0, 0, 1]}]   # the table's top, which no view of the vine shows
camera:                       # a RealSense D435 colour stream, rendered every 5th pixel: 256x144
  mount: {position: [0, 0.05, 0.02], rpy: [0, 0, 0]}   # in the flange frame, looking along its z
  width: 1280
  height: 720
  fx: 910
  fy: 910
  cx: 640
  cy: 360
  stride: 5
  depth_noise: 0.0           # sigma = depth_noise * z^2 (m)
  color_noise: 0.0
  seed: 1
primitives:
  - {name: stalk, shape: cylinder, position: [0.6000, -0.0500, 0.3900], radius: 0.004, half_length: 0.02, color: [0.80, 0.06, 0.05], ooi: true}
  - {name: leaf_front, shape: disc, position: [0.5030, 0.0205, 0.367], rpy: [0, 90, 143.97], semi_axes: [0.035, 0.05], color: [0.22, 0.55, 0.16]}
  - {name: leaf_left, shape: disc, position: [0.5330, 0.0905, 0.4235], rpy: [20, 80, 168.97], semi_axes: [0.04, 0.06], color: [0.25, 0.60, 0.18]}
  - {name: leaf_back, shape: disc, position: [0.7000, -0.1400, 0.4200], rpy: [-15, 75, 123.97], semi_axes: [0.05, 0.07], color: [0.20, 0.50, 0.14]}
  - {name: cane, shape: capsule, position: [0.630, -0.050, 0.435], rpy: [90, 0, 0], radius: 0.012, half_length: 0.45, color: [0.45, 0.30, 0.15]}
  - {name: wire, shape: cylinder, position: [0.660, -0.050, 0.520], rpy: [90, 0, 0], radius: 0.0015, half_length: 0.6, color: [0.60, 0.60, 0.62]}
  - {name: berry_00, shape: sphere, position: [0.6280, -0.0500, 0.3500], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_01, shape: sphere, position: [0.6140, -0.0258, 0.3500], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_02, shape: sphere, position: [0.5860, -0.0258, 0.3500], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_03, shape: sphere, position: [0.5720, -0.0500, 0.3500], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_04, shape: sphere, position: [0.5860, -0.0742, 0.3500], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_05, shape: sphere, position: [0.6140, -0.0742, 0.3500], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_06, shape: sphere, position: [0.6211, -0.0385, 0.3250], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_07, shape: sphere, position: [0.6006, -0.0260, 0.3250], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_08, shape: sphere, position: [0.5795, -0.0375, 0.3250], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_09, shape: sphere, position: [0.5789, -0.0615, 0.3250], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_10, shape: sphere, position: [0.5994, -0.0740, 0.3250], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_11, shape: sphere, position: [0.6205, -0.0625, 0.3250], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_12, shape: sphere, position: [0.6108, -0.0332, 0.3000], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_13, shape: sphere, position: [0.5873, -0.0345, 0.3000], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_14, shape: sphere, position: [0.5814, -0.0573, 0.3000], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_15, shape: sphere, position: [0.6011, -0.0700, 0.3000], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_16, shape: sphere, position: [0.6193, -0.0551, 0.3000], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_17, shape: sphere, position: [0.6010, -0.0360, 0.2750], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_18, shape: sphere, position: [0.5860, -0.0490, 0.2750], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: berry_19, shape: sphere, position: [0.5990, -0.0640, 0.2750], radius: 0.011, color: [0.34, 0.10, 0.42], class: fruit}
  - {name: berry_20, shape: sphere, position: [0.6140, -0.0510, 0.2750], radius: 0.011, color: [0.38, 0.10, 0.46], class: fruit}
  - {name: berry_21, shape: sphere, position: [0.6000, -0.0500, 0.2500], radius: 0.011, color: [0.30, 0.10, 0.38], class: fruit}
  - {name: peduncle, shape: cylinder, position: [0.600, -0.050, 0.362], radius: 0.003, half_length: 0.012, color: [0.35, 0.40, 0.15]}
  - {name: table, shape: box, position: [0.6, 0, -0.02], half_extents: [1.0, 1.0, 0.02], color: [0.55, 0.50, 0.45], class: env}
  - {name: backdrop, shape: box, position: [1.45, 0, 0.5], half_extents: [0.02, 1.5, 1.0], color: [0.80, 0.82, 0.85], class: env}
