# The paper's robot (section 5.1), with the project's defaults for what the paper does not give: the 24 V
# supply, the 4096-count encoder on the motor shaft, the task's 12 A overcurrent threshold, the reference
# limits the paper scenario runs with.
schema: 1
name: paper
robot:
  R: 0.75
  d: 0.3
  r: 0.15
  mc: 30
  mw: 1
  Ic: 15.625
  Iw: 0.005
  Im: 0.0025
  Ra: 2.5
  La: 0.048
  KE: 0.02
  N: 62.55
  KT: 0.2613
  d11: 0.5
  d22: 0.5
  u_max: 24
  counts_per_rev: 256204.8
  right_sign: 1
  left_sign: 1
  current_limit: 12
  v_max: 0.5
  omega_max: 1
  wheel_speed_max: 12
  wheel_accel_max: 20
