# The servo task as in the paper's UR5e experiment (UnveilTaskParams::PaperExperiment()).
d_c: 0.001               # obstacle sphere radius (m)
d_0: 0.01                # influence distance from the sphere surface (m)
k: 0.05                  # v_c2 gain
k_p: 5                   # v_c1 translation gain
k_o: 5                   # v_c1 orientation gain (1/s)
roi_radius: 0.5          # ROI radius r (m)
max_linear_speed: 1      # |v| limit (m/s)
max_angular_speed: 3     # |w| limit (rad/s)
filter_pole: -2.5        # low-pass pole (1/s)
control_period: 0.002    # 500 Hz robot cycle (s)
input_timeout: 0.25      # s; clouds arrive at 15 Hz (67 ms)
r_hat_floor_ratio: 0.001
pivot_lever_ratio: 0.001
vc2_reference: false     # true: the plain O(n·m) sum instead of the grid-indexed one (same result)
vc2_threads: 2           # threads of v_c2 for a cloud of 2^16 obstacle points or more
