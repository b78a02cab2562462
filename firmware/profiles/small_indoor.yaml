# A 1.6 kg indoor robot on N20-class 12 V gear motors (30:1, 12-count quadrature encoders on the motor
# shaft): 66 mm wheels, 140 mm track. Free speed about 1.2 m/s, stall acceleration about 8 m/s^2,
# La/Ra = 0.5 ms. KT = KE (SI units).
schema: 1
name: small_indoor
robot:
  R: 0.07
  d: 0.01
  r: 0.033
  mc: 1.4
  mw: 0.1
  Ic: 0.0046
  Iw: 0.00015
  Im: 0.000027
  Ra: 18.8
  La: 0.0094
  KE: 0.011
  N: 30
  KT: 0.011
  d11: 0.0001
  d22: 0.0001
  u_max: 12
  counts_per_rev: 1440
  current_limit: 1.5
