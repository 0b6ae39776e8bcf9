# The default study: a flow that takes long to settle (start-up Poiseuille flow, viscous time
# L^2/nu = 1 s). The coarse run at L/40 stops itself at steady state, its last snapshot becomes
# the initial condition at L/80, and the fine restart runs until it is steady too, against the
# direct L/80 run from rest (which runs until it is steady). Beside it, a ladder of resolutions:
# L/40 -> L/60 -> L/80, each level from the steady state of the one before. chain_saving.tsv
# compares the routes also at equal accuracy: each one's cost until u_centre_x stays within 1%
# of the direct run's steady value. Keys: sphcore/config/schemas/study.schema.yaml.
threads: 2          # numba threads per simulation job
vtk: false          # VTK time series for every run (large)
studies:
  channel:
    scene: config/scenes/poiseuille_2d.yaml
    coarse: {dp: 2.5e-5, tmax: 1.5}
    fine: {dp: [1.25e-5], restart_tmax: 1.5, direct_tmax: 1.5, tolerance: 0.01}
    ladder: [1.66667e-5, 1.25e-5]   # L/60, L/80
    steady: {quantities: [u_centre_x], window: 0.2, rtol: 0.002}
    reference: {kind: steady_value, quantity: u_centre_x, value: 1.25e-5}   # u_max = F L^2/(8 nu)
    # mDBC no-slip walls first (the baseline of options.tsv); DBC for comparison (its coarse and
    # fine steady states differ by several percent, which the restart must then relax)
    variants:
      - {name: mdbc_slip2, set: ["boundary.default.method=mdbc", "boundary.default.slip=2"]}
      - {name: dbc, set: []}
