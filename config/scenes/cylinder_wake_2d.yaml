# A cylinder wake at Re = U D / nu ~ 100: a periodic channel 8 D long and 4 D wide with no-slip
# plates and a no-slip cylinder (D = 0.1 m) in the middle, all mDBC slip 2, driven by a body
# force (0.8 m/s^2) against the plates' friction and the cylinder's drag; the fluid starts at
# U = 1 m/s. Measured at D/dp = 10 (tests/test_shifting.py, README section Shifting): without
# shifting the particles pair up in the wake (closest pair 0.1 dp) and the wake sheds strongly
# (St 0.25); with Fickian shifting they stay spread (kernel sum >= 0.97 of the median, closest
# pair 0.7 dp), but the wake hardly sheds and the mean flow slows (Re 100 -> 68 over 50 D/U),
# at D/dp = 20 as at 10; with slip 1 or DBC walls it holds its speed. Not the ghost
# interpolation, not the plates (the channel alone is unaffected): the extra drag is on the
# cylinder and the plates, and grows with the coefficient. Advanced shifting with ALE holds the
# speed and sheds (St 0.27) but pairs particles at the cylinder's rear shoulder (a void, 0.76);
# with an imposed inflow (cylinder_schafer_turek_2d2) Fickian shifting sheds at St 0.32
# (README, section Particle shifting).
name: cylinder_wake_2d
description: periodic channel past a no-slip cylinder at Re ~ 100 (mDBC slip 2), Fickian shifting
dim: 2
dp: 0.01
domain: {min: [0.0, -0.05], max: [0.8, 0.45], periodic: [x]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 20.0, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 0.866025}
physics:
  viscosity: {model: laminar, nu: 1.0e-3}
  density_diffusion: {model: molteni, delta: 0.1}
  body_force: [0.8, 0.0]
  shifting: {model: fickian}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [0.8, 0.4], hollow: true, faces: [ymin, ymax]}
  - {type: circle, role: boundary, mk: 1, center: [0.2, 0.2], radius: 0.05}
  - {type: fillbox, seed: [0.6, 0.1], min: [0.0, 0.0], max: [0.8, 0.4], velocity: [1.0, 0.0]}
boundary:
  default: {method: mdbc, slip: 2}
initial: {density: uniform}
time: {tmax: 5.0, output_interval: 0.05}
gauges:
  - {name: v_wake, type: velocity, point: [0.4, 0.2]}
  - {name: u_gap, type: velocity, point: [0.2, 0.325]}
