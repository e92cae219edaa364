# The servo task as in the paper's simulation study (UnveilTaskParams::PaperSimulation()).
# Read by `unveil-study --params FILE`; every field is optional (absent keeps the protocol's value).
d_c: 0.1                 # obstacle sphere radius (m)
d_0: 0.3                 # influence distance from the sphere surface (m)
k: 0.04                  # v_c2 gain, eq. (v_c2)
k_p: 5                   # v_c1 translation gain
k_o: 200                 # v_c1 orientation gain (1/s)
roi_radius: 3.262        # ROI radius r (m)
max_linear_speed: 10     # |v| limit (m/s); the paper's free camera has none
max_angular_speed: 100   # |w| limit (rad/s)
filter_pole: -10         # low-pass pole (1/s); -.inf disables the filter
control_period: 0.002    # s
input_timeout: 0.25      # older inputs are stale: zero twist (s)
r_hat_floor_ratio: 0.001 # the barrier is evaluated at r_hat >= this fraction of d_0
pivot_lever_ratio: 0.001 # the lever |p_hat - p_i| counts as >= this fraction of |p_i|
vc2_reference: false     # true: the plain O(n·m) sum instead of the grid-indexed one (same result)
vc2_threads: 2           # threads of v_c2 for a cloud of 2^16 obstacle points or more
