# Mixed boundary conditions: a periodic channel driven by a body force, free-slip plates (mk 0,
# mDBC slip 3) and a no-slip cylinder (mk 1, mDBC slip 2) in the middle. The plates exert no drag,
# so the flow is held back by the cylinder alone.
name: channel_cylinder_2d
description: periodic channel with free-slip walls and a no-slip cylinder (mixed mDBC conditions)
dim: 2
dp: 2.5e-5
domain: {min: [0.0, -2.5e-4], max: [2.0e-3, 1.25e-3], periodic: [x]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 2.5e-4, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: laminar, nu: 1.0e-6}
  density_diffusion: {model: none}
  body_force: [1.0e-4, 0.0]
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [2.0e-3, 1.0e-3], hollow: true, faces: [ymin, ymax]}
  - {type: circle, role: boundary, mk: 1, center: [1.0e-3, 5.0e-4], radius: 2.0e-4}
  - {type: fillbox, seed: [1.0e-4, 1.0e-4], min: [0.0, 0.0], max: [2.0e-3, 1.0e-3]}
boundary:
  plates: {mk: [0], method: mdbc, slip: 3}
  cylinder: {mk: [1], method: mdbc, slip: 2}
initial: {density: uniform}
time: {tmax: 1.0, output_interval: 0.05}
gauges:
  - {name: u_far, type: velocity, point: [0.0, 5.0e-4]}
