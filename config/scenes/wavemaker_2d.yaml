# Piston wavemaker channel: water 0.4 m deep in a 6 m flume, a vertical piston (mk 1) at x = 0
# moving as x = 0.03 sin(2 pi 0.8 t) makes waves that run up a 1:2.5 beach (mk 2) at the far end.
# mDBC walls: no-slip floor and beach (slip 2), free-slip piston (slip 3).
name: wavemaker_2d
description: piston wavemaker flume with a beach, mDBC walls (moving piston)
dim: 2
dp: 0.02
domain: {min: [-0.7, -0.2], max: [6.2, 1.0]}
fluid: {rho0: 1000.0, gamma: 7.0, coefsound: 20.0}
sph: {kernel: wendland, coefh: 1.0}
physics:
  viscosity: {model: artificial, alpha: 0.01}
  density_diffusion: {model: fourtakas, delta: 0.1}
geometry:
  - {type: box, role: boundary, mk: 0, min: [-0.5, 0.0], max: [6.0, 0.8], hollow: true, faces: [ymin, xmax]}
  - {type: box, role: boundary, mk: 1, min: [-0.2, 0.0], max: [0.0, 0.8]}
  - {type: polygon, role: boundary, mk: 2, vertices: [[4.0, 0.0], [6.0, 0.0], [6.0, 0.8]]}
  - {type: fillbox, seed: [1.0, 0.2], min: [0.0, 0.0], max: [6.0, 0.4]}
boundary:
  default: {method: mdbc, slip: 2}
  piston: {mk: [1], method: mdbc, slip: 3}
motion:
  - {mk: [1], type: sinusoidal, amplitude: [0.03, 0.0], frequency: 0.8}
time: {tmax: 10.0, output_interval: 0.05}
gauges:
  - {name: eta_1m, type: elevation, point: [1.0]}
  - {name: eta_3m, type: elevation, point: [3.0]}
  - {name: runup, type: front, axis: x}
