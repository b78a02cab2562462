# Robustness campaign (diffbot-sim --campaign sim/scenarios/campaign.yaml --csv runs.csv --json summary.json):
# n seeded runs per controller of the paper scenario, each with the true plant drawn from the ranges below,
# a torque pulse, measurement noise and frame loss on the virtual CAN bus. Run i draws the same values for
# every controller (a paired comparison). CI runs ten per controller: --runs 10.
#
# Distributions: {uniform: [low, high]} or {normal: [mean, std]} (truncated at mean +- 3 std). A key with a
# vector value (disturbance.pulse_torque) draws each component independently. Any scenario key can be drawn
# or set (diffbot-sim --list-keys). The controllers keep their nominal parameters (controller.nominal.*).
campaign:
  n: 200
  seed: 1
  controllers: [ionc, nbc, hosm, pi]
  bus: virtual          # the firmware task in float32 over the virtual bus; none: the in-process loop
  failure:
    goal_error: 0.1     # [m] final position error above this is a failure
    saturation: 0.05    # saturated on more than 5 % of the ticks after 0.5 s is a failure
                        # (a NaN/Inf figure or a rejected controller input is always a failure)

scenario:               # applied to every run before the draws
  duration: 30
  # The planner fed by the true pose: the controllers see the same references, and 800 runs fit in minutes
  # (with the rendered camera, references: vision, a run takes about 2.5 s instead of 0.03 s).
  references: truth
  # The bench node enables the controller once the reference stream runs. Enabled before the first
  # reference frame arrived (0.05 s, the default: two frames at 30 Hz, both lost with probability loss^2)
  # the task faults at once with a reference timeout, which latches; no controller is to blame for that.
  bus.enable_at: 0.2

draws:
  plant.mc: {uniform: [24, 36]}          # body mass, nominal 30 kg (+-20 %)
  plant.payload: {uniform: [0, 30]}      # payload on the body, 0 .. +100 % of the body mass
  plant.Ra: {uniform: [2.0, 3.25]}       # armature resistance, nominal 2.5 Ohm (-20 % .. +30 %)
  plant.KT: {uniform: [0.209, 0.3136]}   # torque constant, nominal 0.2613 N m/A (-20 % .. +20 %)
  plant.KE: {uniform: [0.016, 0.024]}    # back-EMF constant, nominal 0.02 V s/rad (+-20 %)
  plant.La: {uniform: [0.0384, 0.0576]}  # armature inductance, nominal 0.048 H (+-20 %)
  plant.d11: {uniform: [0.25, 1.0]}      # right wheel damping, nominal 0.5 N m s/rad (-50 % .. +100 %)
  plant.d22: {uniform: [0.25, 1.0]}      # left wheel damping, drawn independently
  plant.r: {uniform: [0.1485, 0.1515]}   # wheel radius, nominal 0.15 m (+-1 %; the odometry keeps 0.15)
  disturbance.pulse_start: {uniform: [2, 20]}     # [s]
  disturbance.pulse_duration: {uniform: [0.1, 1.0]}  # [s]
  disturbance.pulse_torque: {uniform: [-3, 3]}    # [N m] on each wheel, independently
  noise.wheel_speed: {uniform: [0, 0.02]}         # [rad/s] std of the wheel-speed measurement
  noise.current: {uniform: [0, 0.01]}             # [A] std of the current measurement
  bus.loss: {uniform: [0, 0.1]}                   # probability a frame is lost, every stream
