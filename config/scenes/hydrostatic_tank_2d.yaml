# Still water in a 2 m x 1.2 m tank, depth H = 0.9 m (the Adami, Hu & Adams 2012 tank at g = 9.81).
# Analytic: p(y) = rho0 g (H - y). See sphcore/data/README.md section 2.
name: hydrostatic_tank_2d
description: still water, depth 0.9 m, DBC walls
dim: 2
dp: 0.02
domain: {min: [-0.15, -0.15], max: [2.15, 1.3]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.01}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [2.0, 1.2], hollow: true, faces: [xmin, xmax, ymin]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [2.0, 0.9]}
time: {tmax: 1.5, output_interval: 0.05}
gauges:
  - {name: p_mid, type: pressure, point: [1.0, 0.45]}
  - {name: p_bottom, type: pressure, point: [1.0, 0.0], kclimit: 0.2}
  - {name: eta_mid, type: elevation, point: [1.0]}
