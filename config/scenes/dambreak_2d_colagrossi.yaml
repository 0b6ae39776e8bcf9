# 2D dam break of Colagrossi & Landrini (2003) / Buchner (2002): H = 0.6 m, a 2H x H column in a
# tank 5.366H long; pressure probe on the right wall at (5.366H, 0.2H), and P1 of Lobovsky et al.
# (2014) / De Courcy et al. (2024), 6 mm above the floor on the same wall (read from the wall
# particles: at H/40 it lies below the first fluid row).
# Reference: sphcore/data/buchner_p_wall_jaxsph.csv (T = t sqrt(g/H), p/(rho g H)).
name: dambreak_2d_colagrossi
description: Colagrossi dam break, H = 0.6 m, with the Buchner wall pressure probe
dim: 2
dp: 0.015
domain: {min: [-0.1, -0.1], max: [3.32, 2.0]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.02}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [3.2196, 1.8], hollow: true, faces: [xmin, xmax, ymin]}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [1.2, 0.6]}
time: {tmax: 2.0, output_interval: 0.01, cfl: 0.2, integrator: symplectic}
gauges:
  - {name: p_probe, type: pressure, point: [3.2196, 0.12], kclimit: 0.2}
  - {name: p_wall, type: pressure, point: [3.2196, 0.12], kclimit: 0.2, of: boundary}  # the wall particles (mDBC)
  - {name: p1, type: pressure, point: [3.2196, 0.006], kclimit: 0.2, of: boundary}  # below the first fluid row at H/40: the wall's own pressure
  - {name: front, type: front, axis: x}
