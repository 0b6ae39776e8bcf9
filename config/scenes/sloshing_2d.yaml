# Sloshing in a closed 1 m x 1 m tank filled to h = 0.5 m, mDBC no-slip walls, forced by a
# horizontal sinusoidal motion of the whole tank at its first natural frequency (linear theory,
# omega^2 = g k tanh(k h), k = pi/L: T1 = 1.1817 s, f1 = 0.8462 Hz; see
# sphcore/data/sloshing_linear_frequencies.csv for the formula).
name: sloshing_2d
description: resonant sloshing, tank translated sinusoidally at f1, mDBC slip 2 walls
dim: 2
dp: 0.02
domain: {min: [-0.3, -0.3], max: [1.3, 1.3]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.2}
physics:
  viscosity: {model: artificial, alpha: 0.01}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [0.0, 0.0], max: [1.0, 1.0], hollow: true}
  - {type: box, role: fluid, mk: 0, min: [0.0, 0.0], max: [1.0, 0.5]}
boundary:
  default: {method: mdbc, slip: 2}
motion:
  - {mk: [0], type: sinusoidal, amplitude: [0.005, 0.0], frequency: 0.8462}
time: {tmax: 11.817, output_interval: 0.02}
gauges:
  - {name: eta_left, type: elevation, point: [0.05]}
  - {name: eta_right, type: elevation, point: [0.95]}
  - {name: p_left, type: pressure, point: [0.0, 0.25], kclimit: 0.2}
