# A 100 kg logistics base: 200 mm wheels, 600 mm track, 48 V brushed gear motors 20:1 with 1024-line
# encoders. Free speed about 2 m/s, La/Ra = 1.7 ms. KT = KE (SI units).
schema: 1
name: heavy_100kg
robot:
  R: 0.3
  d: 0.05
  r: 0.1
  mc: 90
  mw: 5
  Ic: 7.5
  Iw: 0.065
  Im: 0.0125
  Ra: 3.84
  La: 0.0065
  KE: 0.12
  N: 20
  KT: 0.12
  d11: 0.05
  d22: 0.05
  u_max: 48
  counts_per_rev: 81920
  current_limit: 20
