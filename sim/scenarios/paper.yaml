# The paper's section 7 scenario: initial pose [0 0 0], desired pose [3.8 -0.8 0], T = 0.01 s.
# Every key here can be changed from the command line with --set key=value (diffbot-sim --list-keys).
name: paper
T: 0.01
duration: 30
seed: 1
start: [0, 0, 0]
goal: [3.8, -0.8, 0]

# The TRUE plant (section 5.1 parameters). The controller keeps its nominal values (controller.nominal.*).
plant:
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
  payload: 0
  u_max: 24
  integrator: rk4
  substeps: 10

controller:
  scalar: double

# References (v_r, omega_r) from the stereo pipeline on rendered images (section 6), 30 Hz, or "truth".
references: vision
vision:
  rate: 30
  noise: 2

# The paper's planner (47)-(52); "pose" is the pose controller of docs/planner.md.
planner:
  type: paper
  v_nominal: 0.2
