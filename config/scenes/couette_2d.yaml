# Start-up plane Couette flow (Morris, Fox & Zhu 1997): plates at y = 0 (fixed) and y = L = 1 mm
# (moving at v0 = 1.25e-5 m/s along x from t = 0), periodic in x, nu = 1e-6 m^2/s, fluid at rest.
# Reference: sphcore/data/couette_startup_series.csv (eta = y/L, tau = nu t/L^2).
name: couette_2d
description: Morris 1997 start-up Couette flow between mDBC no-slip plates, the upper one moving
dim: 2
dp: 2.5e-5
domain: {min: [0.0, -2.5e-4], max: [5.0e-4, 1.25e-3], periodic: [x]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 1.25e-4, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: laminar, nu: 1.0e-6}
  density_diffusion: {model: none}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [5.0e-4, 1.0e-3], hollow: true, faces: [ymin]}
  - {type: box, role: boundary, mk: 1, min: [0.0, 0.0], max: [5.0e-4, 1.0e-3], hollow: true, faces: [ymax]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [5.0e-4, 1.0e-3]}
boundary:
  default: {method: mdbc, slip: 2}
motion:
  - {mk: [1], type: linear, velocity: [1.25e-5, 0.0]}
initial: {density: uniform}
time: {tmax: 1.0, output_interval: 0.0225}
steady: {quantities: [u_centre_x], window: 0.2, rtol: 0.002}
gauges:
  - {name: u_centre, type: velocity, point: [2.5e-4, 5.0e-4]}
