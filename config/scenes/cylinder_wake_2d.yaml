# A cylinder wake at Re = U D / nu ~ 100: a periodic channel 8 D long and 4 D wide with no-slip
# plates and a no-slip cylinder (D = 0.1 m) in the middle, all mDBC slip 2, driven by a body
# force (0.8 m/s^2) against the plates' friction and the cylinder's drag; the fluid starts at
# U = 1 m/s. Fickian shifting with the fluid volume held: in this closed channel the shift lets
# the mean density drift (+4.8% by 5 s), the pressure level climbs with it, the flow slows
# (Re 100 -> 62) and the wake does not shed. A background pressure of 3000 Pa (above the wake's
# suction) keeps the fluid out of tension: without it particles pair behind the cylinder and
# break through the plates. Measured at D/dp = 10 over the full 50 D/U (tests/validation/test_shifting.py,
# README section Particle shifting).
name: cylinder_wake_2d
description: periodic channel past a no-slip cylinder at Re ~ 100 (mDBC slip 2), Fickian shifting with the fluid volume held
dim: 2
dp: 0.01
domain: {min: [0.0, -0.05], max: [0.8, 0.45], periodic: [x]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 20.0, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 0.866025}
physics:
  viscosity: {model: laminar, nu: 1.0e-3}
  density_diffusion: {model: molteni, delta: 0.1}
  body_force: [0.8, 0.0]
  shifting: {model: fickian, hold_volume: true}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [0.8, 0.4], hollow: true, faces: [ymin, ymax]}
  - {type: circle, role: boundary, mk: 1, center: [0.2, 0.2], radius: 0.05}
  - {type: fillbox, seed: [0.6, 0.1], min: [0.0, 0.0], max: [0.8, 0.4], velocity: [1.0, 0.0]}
boundary:
  default: {method: mdbc, slip: 2}
initial: {density: uniform, pressure: 3000.0}
time: {tmax: 5.0, output_interval: 0.05}
gauges:
  - {name: v_wake, type: velocity, point: [0.4, 0.2]}
  - {name: u_gap, type: velocity, point: [0.2, 0.325]}
