# Schafer & Turek (1996) benchmark 2D-2: the channel and cylinder of 2D-1
# (cylinder_schafer_turek_2d.yaml) with Um = 1.5 m/s (mean U = 1 m/s): Re = U D / nu = 100, a wake
# that sheds. Reference (their Table 4): St = D f / U = 0.295..0.305, C_D max 3.22..3.24, C_L max
# 0.99..1.01. The open-boundary wake of issue 14: does shifting keep the flow free of voids and
# let it shed? Measured at D/dp = 10 over 6 s (tests/validation/test_shifting.py, slow;
# validation/schafer_turek): with Fickian shifting and its ALE terms the wake sheds at St 0.299
# (2..6 s), the kernel sum stays above 0.94 of the median after 20 D/U (closest pair 0.55 dp) and
# the wake's within 1% of the inflow's; the bare shift gave St 0.317, 0.86, 0.35 dp and a wake
# thinned to 0.93; unshifted St 0.294, 0.84, 0.19 dp. Mean C_D 2.65 (relative to rho0 and the
# nominal U) against about 3.2: D/dp = 10 puts one particle across the boundary layer
# (D / sqrt(Re)). At D/dp = 20: `--dp 0.005`, 3 s (tests/validation/test_schafer_turek.py, slow).
name: cylinder_schafer_turek_2d2
description: Schafer-Turek 2D-2, a cylinder wake at Re = 100 with a parabolic inlet (open boundaries), Fickian shifting with its ALE terms
dim: 2
dp: 0.01
domain: {min: [-0.12, -0.1], max: [2.32, 0.51]}
fluid: {rho0: 1000.0, c0: 20.0, gravity: [0.0, 0.0]}  # 10 x the largest speed (about 2 m/s past the cylinder)
physics:
  viscosity: {model: laminar, nu: 1.0e-3}
  density_diffusion: {model: molteni, delta: 0.2}
  # ale: without its continuity term the shift spreads the wake's particles apart at an unchanged
  # density, which the outlet's pressure pins: the fluid thins (D/dp 10: kernel sum 0.93, count -7% by 6 s)
  shifting: {model: fickian, ale: true}
boundary:
  default: {method: mdbc, slip: 2}
geometry:
  - {type: box, role: boundary, mk: 0, min: [-0.1, 0.0], max: [2.3, 0.41], hollow: true, faces: [ymin, ymax]}
  - {type: circle, role: boundary, mk: 1, center: [0.2, 0.2], radius: 0.05}
  - {type: fillbox, seed: [1.0, 0.1], min: [0.0, 0.0], max: [2.2, 0.41]}
open_boundaries:
  zones:
    - name: inlet
      mk: 10
      box: {min: [-0.08, 0.0], max: [0.0, 0.41]}
      direction: +x
      velocity:
        mode: series
        series: {time: [0.0, 1.0], value: [0.0, 1.5]}  # ramped over 1 s: a sudden start rings in the channel
        profile: {axis: y, type: parabolic, range: [0.0, 0.41], peak: 1.5}
      density: {mode: extrapolated}
    - name: outlet
      mk: 11
      box: {min: [2.2, 0.0], max: [2.28, 0.41]}
      direction: -x
      velocity: {mode: extrapolated}
      # above the wake's suction (about rho U^2 past the shoulders): negative pressures open voids
      density: {mode: fixed, pressure: 1500.0}
initial: {density: uniform, pressure: 1500.0}
time: {tmax: 6.0, output_interval: 0.05}
gauges:
  - {name: drag, type: force, mk: [1], reference_pressure: 1500.0}  # drag_x: the run's force; drag_relative_x: less the background's pair sum
  - {name: v_wake, type: velocity, point: [0.45, 0.2]}
