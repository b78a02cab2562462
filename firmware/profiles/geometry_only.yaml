# What a user with a tape measure and a battery label knows: wheel radius, half track, supply. Everything
# else starts from the documented defaults (docs/robot_profile.md) for the identifier to learn on line.
schema: 1
name: geometry_only
robot:
  r: 0.0975
  R: 0.19
  u_max: 12
