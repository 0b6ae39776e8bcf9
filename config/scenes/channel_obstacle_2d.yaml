# A river-like reach: a subcritical free-surface flow, q = 0.06 m^2/s, 0.15 m deep at 0.4 m/s
# (Fr = 0.33), over a cosine bump 0.028 m high and 0.5 m long on a horizontal free-slip bed
# (mDBC slip 3). Subcritical flow takes one condition at each end: the inlet imposes the
# discharge under a level calculated from the fluid beside it, the outlet a fixed level with the
# velocity extrapolated. Without bed friction the energy E = eta + u^2 / 2g is the same along
# the reach, so the level is 0.15 m at both ends and dips over the bump to 0.1447 m at its
# crest (q = u d and E conserved: d = 0.1167 m over the crest; the critical bump is 0.051 m).
# The bump's height passes the normals check at dp = 0.02 and 0.01 m; at 0.005 m it refuses 4 wall
# particles beside the slope, where fill points land on the interface.
# The flow starts uniform and relaxes in a few flow-throughs (2 m at 0.4 m/s), longer at a
# finer dp: its coarse-to-fine chain is config/studies/open_channel.yaml.
name: channel_obstacle_2d
description: subcritical channel over a bump, inflow discharge under a calculated level, fixed outlet level (open boundaries)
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
  # for the buffers (8 cm: 3 layers and 2h at dp = 0.02). On the lattice, its layers leave a
  # staircase under the slopes that costs the reach 4 mm of head at dp = 0.02 and damps its
  # seiche; `conformal: true` draws them along the outline and keeps the head (0.85 mm), but the
  # seiche then rings on undamped and the study's coarse run is not steady within 30 s. With an
  # absorbing outlet as well (its surface mode absorbing, discharge 0.06) the seiche is gone, but
  # the reach then settles by itself within 7 to 10 s and the chain saves little (README)
  - type: polygon
    role: boundary
    mk: 0
    vertices: [[-0.15, 0.0], [0.75, 0.00000], [0.8, 0.00267], [0.85, 0.00967], [0.9, 0.01833], [0.95, 0.02533], [1, 0.02800],
               [1.05, 0.02533], [1.1, 0.01833], [1.15, 0.00967], [1.2, 0.00267], [1.25, 0.00000], [2.15, 0.0], [2.15, -0.08], [-0.15, -0.08]]
  - {type: fillbox, seed: [0.4, 0.05], min: [0.0, 0.0], max: [2.0, 0.15], velocity: [0.4, 0.0]}
# a remap into this scene keeps the source's fluid mass to a particle: the reach's level is set by
# its volume, and each column's surface on its nearest new row lost 2-3% of it from a coarse run
# (the restart then filled for more than a flow-through, its seiche ringing 4% of the volume)
initial: {remap_surface: keep_mass}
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
      surface: {mode: fixed, level: 0.15}
time: {tmax: 30.0, output_interval: 0.1}
# steady: the volume and the levels within 2% over 2 s (the outflow counts whole particles, too
# coarse a signal for the test; it is compared over a window in the tests and the study)
steady: {quantities: [fluid_volume, level_inlet, eta_bump], window: 2.0, rtol: 0.02, min_time: 4.0}
gauges:
  - {name: eta_up, type: elevation, point: [0.5]}
  - {name: eta_bump, type: elevation, point: [1.0]}
  - {name: eta_down, type: elevation, point: [1.5]}
