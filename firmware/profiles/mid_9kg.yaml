# A 9 kg research platform in the class of the Pioneer 3-DX: 195 mm wheels, 380 mm track, 12 V brushed
# gear motors 38.3:1 with 500-line encoders. Free speed about 1.2 m/s, La/Ra = 0.93 ms. KT = KE (SI units).
schema: 1
name: mid_9kg
robot:
  R: 0.19
  d: 0.02
  r: 0.0975
  mc: 8
  mw: 0.5
  Ic: 0.23
  Iw: 0.0053
  Im: 0.0012
  Ra: 2.67
  La: 0.0025
  KE: 0.0255
  N: 38.3
  KT: 0.0255
  d11: 0.01
  d22: 0.01
  u_max: 12
  counts_per_rev: 76600
  current_limit: 6
