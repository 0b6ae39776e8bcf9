# Plane Poiseuille flow through open ends (docs/physics.md §14): a channel H = 0.1 m high and
# L = 0.5 m long between no-slip plates (mDBC slip 2), a parabolic inflow u = 4 U y (H - y) / H^2
# with U = 0.1 m/s at x = 0 and a pressure outlet (p = 0, velocity extrapolated) at x = L.
# nu = 1e-3 m^2/s: Re = U_mean H / nu = 6.7; the pressure falls by G = 8 rho0 nu U / H^2 = 80 Pa/m,
# 40 Pa over the channel, so c0 >= sqrt(100 x 40 / rho0) = 2 m/s keeps the density within 1%.
# Reference: the parabola, and the same flow driven by a body force G / rho0 in a periodic channel.
name: poiseuille_open_2d
description: Poiseuille flow with a parabolic inlet and a pressure outlet (open boundaries)
dim: 2
dp: 0.005
domain: {min: [-0.05, -0.03], max: [0.55, 0.13]}
fluid: {rho0: 1000.0, c0: 3.0, gravity: [0.0, 0.0]}
physics:
  viscosity: {model: laminar, nu: 1.0e-3}
  density_diffusion: {model: molteni}
boundary:
  default: {method: mdbc, slip: 2}
geometry:
  # the plates run through both buffers and 2h beyond them
  - {type: box, role: boundary, mk: 0, min: [-0.04, 0.0], max: [0.54, 0.1], hollow: true, faces: [ymin, ymax]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [0.5, 0.1]}
open_boundaries:
  zones:
    - name: inlet
      mk: 10
      box: {min: [-0.04, 0.0], max: [0.0, 0.1]}  # deep enough for the layers up to dp = 0.013
      direction: +x
      # ramped up over 1 s: a sudden start rings as a quarter-wave resonator (period 4 L / c0)
      velocity:
        mode: series
        series: {time: [0.0, 1.0], value: [0.0, 0.1]}
        profile: {axis: y, type: parabolic, range: [0.0, 0.1], peak: 0.1}
      density: {mode: extrapolated}
    - name: outlet
      mk: 11
      box: {min: [0.5, 0.0], max: [0.54, 0.1]}
      direction: -x
      velocity: {mode: extrapolated}
      density: {mode: fixed, pressure: 0.0}
initial: {density: uniform}
time: {tmax: 3.0, output_interval: 0.1}
steady: {quantities: [outflow_outlet, u_mid_x], window: 0.5, rtol: 0.01, min_time: 1.0}
gauges:
  - {name: u_mid, type: velocity, point: [0.25, 0.05]}
  - {name: p_in, type: pressure, point: [0.1, 0.05]}
  - {name: p_out, type: pressure, point: [0.4, 0.05]}
