# A tiny coarse-to-fine study for the SLURM test: Poiseuille at L/20 -> L/40, a few ms each.
threads: 1
vtk: false
studies:
  tiny:
    scene: config/scenes/poiseuille_2d.yaml
    coarse: {dp: 5.0e-5, tmax: 0.02}
    fine: {dp: [2.5e-5], restart_tmax: 0.01, direct_tmax: 0.02}
    set: ["time.output_interval=0.005"]
    reference: {kind: steady_value, quantity: u_centre_x, value: 1.25e-5}
