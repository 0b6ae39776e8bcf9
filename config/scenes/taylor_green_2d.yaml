# The 2D Taylor-Green vortex at Re = U L / nu = 100 on the periodic unit square (U = 1 m/s,
# L = 1 m, nu = 0.01 m^2/s): no walls, no gravity; the vortex decays as exp(-8 pi^2 t / Re).
# The reference is analytic (sphcore.physics.flows.taylor_green; sphcore/data/taylor_green_2d_decay.csv).
# Without shifting the lattice is stretched at the four stagnation points (strain rate 2 pi U/L)
# until, by t ~ 0.1 L/U at any dp, the kernel no longer spans the gaps and the vortex falls apart.
# The advanced model keeps the particles spread (its shift does not scale with |v| as the Fickian
# one does, which vanishes at a stagnation point); with no free surface its surface treatment is
# off, and its coefficient is 40 x DualSPHysics' free-surface default (README, section Shifting,
# gives the figures of each model).
name: taylor_green_2d
description: Taylor-Green vortex, Re = 100, periodic, with advanced shifting
dim: 2
dp: 0.02
domain: {min: [0.0, 0.0], max: [1.0, 1.0], periodic: [x, y]}
fluid: {rho0: 1000.0, gamma: 7.0, c0: 10.0, gravity: [0.0, 0.0]}
sph: {kernel: wendland, coefh: 1.2}  # h = 1.7 dp
physics:
  viscosity: {model: laminar, nu: 0.01}
  density_diffusion: {model: molteni, delta: 0.1}
  shifting: {model: advanced, coefficient: -0.4, free_surface_threshold: 0}
geometry:
  - {type: box, role: fluid, min: [0.0, 0.0], max: [1.0, 1.0]}
initial: {density: uniform, flow: {type: taylor_green, speed: 1.0, length: 1.0}}
time: {tmax: 2.0, output_interval: 0.05}
