# A small 3D dam break: a 0.4 x 0.67 x 0.3 m column in a 1.6 x 0.67 x 0.4 m tank (the geometry of
# DualSPHysics' CaseDambreak, without the obstacle).
name: dambreak_3d
description: small 3D dam break
dim: 3
dp: 0.03
domain: {min: [-0.15, -0.15, -0.15], max: [1.75, 0.82, 0.8]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 0.866025}
physics:
  viscosity: {model: artificial, alpha: 0.02}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0, 0.0], max: [1.6, 0.67, 0.6], hollow: true, faces: [xmin, xmax, ymin, ymax, zmin]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0, 0.0], max: [0.4, 0.67, 0.3]}
time: {tmax: 1.0, output_interval: 0.05}
gauges:
  - {name: front, type: front, axis: x}
