# A river-like reach: a subcritical free-surface flow, q = 0.06 m^2/s, 0.15 m deep at 0.4 m/s
# (Fr = 0.33), over a cosine bump 0.028 m high and 0.5 m long on a horizontal free-slip bed
# (mDBC slip 3). Subcritical flow takes one condition at each end: the inlet imposes the
# discharge under a level calculated from the fluid beside it, the outlet a mean level of
# 0.15 m with the velocity extrapolated. Without bed friction the energy E = eta + u^2 / 2g is
# the same along the reach, so the level is 0.15 m at both ends and dips over the bump to
# 0.1447 m at its crest (q = u d and E conserved: d = 0.1167 m over the crest; the critical bump
# is 0.051 m).
# The outlet absorbs the long waves that reach it (Flather's condition, surface mode absorbing,
# about the inlet's discharge): with a fixed level there, the reach's seiche (4 L / sqrt(g d) =
# 6.6 s) reflects at both ends and rings on for tens of seconds over a free-slip bed.
# The bed is drawn along its outline (conformal): on the lattice its layers leave a staircase
# under the bump's slopes that costs the reach 4 mm of head at dp = 0.02 (README).
# The flow starts uniform and settles within two flow-throughs (2 m at 0.4 m/s): its
# coarse-to-fine chain is config/studies/open_channel.yaml.
name: channel_obstacle_2d
description: subcritical channel over a bump, inflow discharge under a calculated level, absorbing outlet level (open boundaries)
dim: 2
dp: 0.01
domain: {min: [-0.2, -0.1], max: [2.2, 0.3]}
fluid: {rho0: 1000.0, c0: 15.0}
physics:
  viscosity: {model: artificial, alpha: 0.01}
  density_diffusion: {model: fourtakas}
boundary:
  default: {method: mdbc, slip: 3}  # free slip: the reach has no bed friction (E is conserved)
geometry:
  # the bed with its bump, one outline (its interface is the polygon's top edges), deep enough
  # for the buffers (8 cm: 3 layers and 2h at dp = 0.02), its layers drawn along the outline
  - type: polygon
    role: boundary
    mk: 0
    conformal: true
    vertices: [[-0.15, 0.0], [0.75, 0.00000], [0.8, 0.00267], [0.85, 0.00967], [0.9, 0.01833], [0.95, 0.02533], [1, 0.02800],
               [1.05, 0.02533], [1.1, 0.01833], [1.15, 0.00967], [1.2, 0.00267], [1.25, 0.00000], [2.15, 0.0], [2.15, -0.08], [-0.15, -0.08]]
  - {type: fillbox, seed: [0.4, 0.05], min: [0.0, 0.0], max: [2.0, 0.15], velocity: [0.4, 0.0]}
open_boundaries:
  zones:
    - name: inlet
      mk: 10
      box: {min: [-0.08, 0.0], max: [0.0, 0.25]}
      direction: +x
      velocity: {mode: discharge, discharge: 0.06}
      density: {mode: hydrostatic}
      surface: {mode: calculated, level: 0.15}
    - name: outlet
      mk: 11
      box: {min: [2.0, 0.0], max: [2.08, 0.25]}
      direction: -x
      velocity: {mode: extrapolated}
      density: {mode: hydrostatic}
      surface: {mode: absorbing, level: 0.15, discharge: 0.06}  # the mean outflow is the inlet's
time: {tmax: 30.0, output_interval: 0.1}
# steady: the means of the volume and the levels over successive 1.5 s within 0.5% (their
# instantaneous values are noisy, 3 to 6% at dp = 0.02; the outflow counts whole particles, too
# coarse a signal for the test: it is compared over a window in the tests and the study)
steady: {quantities: [fluid_volume, level_inlet, eta_bump], test: means, window: 1.5, rtol: 0.005, min_time: 4.0}
gauges:
  - {name: eta_up, type: elevation, point: [0.5]}
  - {name: eta_bump, type: elevation, point: [1.0]}
  - {name: eta_down, type: elevation, point: [1.5]}
