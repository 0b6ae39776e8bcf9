# 2D dam break as Martin & Moyce (1952), n^2 = 2: a 1 x 2 water column at the left of a 4 x 3
# tank. Reference: sphcore/data/martin_moyce_front.csv (Z = x/a, T = t sqrt(2g/a)).
name: dambreak_2d
description: Martin & Moyce dam break, a = 1 m column of height 2 m in a 4 m x 3 m tank
dim: 2
dp: 0.02
domain: {min: [-0.2, -0.2], max: [4.2, 3.5]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.02}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [4.0, 3.0], hollow: true, faces: [xmin, xmax, ymin]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [1.0, 2.0]}
time: {tmax: 1.0, output_interval: 0.02, cfl: 0.2, integrator: symplectic}
gauges:
  - {name: front, type: front, axis: x}
  - {name: eta_column, type: elevation, point: [0.1]}
  - {name: p_right_wall, type: pressure, point: [3.99, 0.2], kclimit: 0.2}
