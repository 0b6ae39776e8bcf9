# The small 3D reach: a subcritical free-surface channel, 0.3 m wide and 0.15 m deep at 0.4 m/s
# (Q = 0.018 m^3/s, Fr = 0.33), flowing around a round pier (D = 0.08 m, a quarter of the width; DBC)
# between free-slip walls (mDBC slip 3). As in channel_obstacle_2d, the inlet imposes the
# discharge under a level calculated from the fluid (the mean over its columns across the
# opening), the outlet a fixed level with the velocity extrapolated. At dp = 0.02 m it has about
# 6600 fluid particles: a set-up to try the 3D zones on, not a validation case.
name: channel_obstacle_3d
description: subcritical 3D channel around a pier, inflow discharge under a calculated level, fixed outlet level (open boundaries)
dim: 3
dp: 0.02
domain: {min: [-0.2, -0.1, -0.1], max: [1.2, 0.4, 0.35]}
fluid: {rho0: 1000.0, c0: 15.0}
physics:
  viscosity: {model: artificial, alpha: 0.01}
  density_diffusion: {model: fourtakas}
boundary:
  walls: {mk: [0], method: mdbc, slip: 3}
  pier: {mk: [1], method: dbc}  # its foot on the bed has no single normal at this dp
geometry:
  # bed and side walls, through the buffers and 2h beyond them
  - {type: box, role: boundary, mk: 0, min: [-0.15, 0.0, 0.0], max: [1.15, 0.3, 0.3], hollow: true, faces: [zmin, ymin, ymax]}
  - {type: cylinder, role: boundary, mk: 1, center: [0.5, 0.15, 0.0], radius: 0.04, length: 0.3, axis: z}
  - {type: fillbox, seed: [0.2, 0.1, 0.05], min: [0.0, 0.0, 0.0], max: [1.0, 0.3, 0.15], velocity: [0.4, 0.0, 0.0]}
open_boundaries:
  zones:
    - name: inlet
      mk: 10
      box: {min: [-0.08, 0.0, 0.0], max: [0.0, 0.3, 0.25]}
      direction: +x
      velocity: {mode: discharge, discharge: 0.018}
      density: {mode: hydrostatic}
      surface: {mode: calculated, level: 0.15}
    - name: outlet
      mk: 11
      box: {min: [1.0, 0.0, 0.0], max: [1.08, 0.3, 0.25]}
      direction: -x
      velocity: {mode: extrapolated}
      density: {mode: hydrostatic}
      surface: {mode: fixed, level: 0.15}
time: {tmax: 5.0, output_interval: 0.1}
gauges:
  - {name: drag, type: force, mk: [1]}
  - {name: eta_up, type: elevation, point: [0.3, 0.15]}
  - {name: eta_side, type: elevation, point: [0.5, 0.05]}
  - {name: eta_down, type: elevation, point: [0.75, 0.15]}
