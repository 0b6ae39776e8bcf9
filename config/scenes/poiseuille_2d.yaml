# Start-up plane Poiseuille flow (Morris, Fox & Zhu 1997): plates at y = 0 and y = L = 1 mm,
# periodic in x, body force F = 1e-4 m/s^2, nu = 1e-6 m^2/s -> u_max = F L^2/(8 nu) = 1.25e-5 m/s.
# Reference: sphcore/data/poiseuille_startup_series.csv (eta = y/L, tau = nu t/L^2).
name: poiseuille_2d
description: Morris 1997 start-up Poiseuille flow between DBC plates
dim: 2
dp: 2.5e-5
domain: {min: [0.0, -2.5e-4], max: [5.0e-4, 1.25e-3], periodic: [x]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 1.25e-4, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: laminar, nu: 1.0e-6}
  density_diffusion: {model: none}
  body_force: [1.0e-4, 0.0]
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [5.0e-4, 1.0e-3], hollow: true, faces: [ymin, ymax]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [5.0e-4, 1.0e-3]}
initial: {density: uniform}
time: {tmax: 1.5, output_interval: 0.0225}
steady: {quantities: [u_centre_x], window: 0.2, rtol: 0.002}
gauges:
  - {name: u_centre, type: velocity, point: [2.5e-4, 5.0e-4]}
