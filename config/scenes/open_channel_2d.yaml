# Laminar free-surface channel (the DualSPHysics OpenChannel case): a horizontal no-slip bed
# (mDBC slip 2) under gravity tilted by 5 degrees, (0.855, -9.773) m/s^2, water H = 1 m deep,
# nu = 0.0534 m^2/s: u(y) = (g_x / nu)(H y - y^2 / 2) = 16 y - 8 y^2, u_s = 8 m/s at the surface,
# mean 5.34 m/s, Fr = 1.71 (supercritical: the inlet imposes velocity and level, the outlet
# extrapolates both). Reference: the laminar profile; the flow starts on it (initial.flow).
# dp = 0.08 as in DualSPHysics' case: the initial fluid has 13 rows (1.04 m, the lattice snaps
# the box), the inlet 12 below its level of 1 m; the layer settles at 0.99 m.
name: open_channel_2d
description: laminar open channel with a parabolic inflow at a fixed level and an extrapolating outflow
dim: 2
dp: 0.08
domain: {min: [-0.6, -0.4], max: [8.6, 1.6]}
fluid: {rho0: 1000.0, c0: 100.0, gravity: [0.855, -9.773]}
physics:
  viscosity: {model: laminar, nu: 0.0534}
  density_diffusion: {model: fourtakas}
boundary:
  default: {method: mdbc, slip: 2}
geometry:
  - {type: box, role: boundary, mk: 0, min: [-0.5, 0.0], max: [8.5, 1.4], hollow: true, faces: [ymin]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [8.0, 1.0]}
open_boundaries:
  zones:
    - name: inlet
      mk: 10
      box: {min: [-0.32, 0.0], max: [0.0, 1.0]}
      direction: +x
      velocity: {mode: profile, profile: {axis: y, type: parabolic, range: [0.0, 2.0], peak: 8.0}}  # 16 y - 8 y^2
      density: {mode: extrapolated}
      surface: {mode: fixed, level: 1.0}
    - name: outlet
      mk: 11
      box: {min: [8.0, 0.0], max: [8.32, 1.4]}
      direction: -x
      velocity: {mode: extrapolated}
      density: {mode: extrapolated}
initial: {flow: {type: open_channel, speed: 8.0, length: 1.0}}
time: {tmax: 3.0, output_interval: 0.05}
steady: {quantities: [outflow_outlet, depth_mid], window: 0.5, rtol: 0.02, min_time: 1.0}
gauges:
  - {name: depth_mid, type: elevation, point: [4.0]}
  - {name: u_mid, type: velocity, point: [4.0, 0.5]}
