# The channel chain with a sweep over the DDT model and two fine spacings.
threads: 2
vtk: false
studies:
  channel_sweep:
    scene: config/scenes/poiseuille_2d.yaml
    coarse: {dp: 5.0e-5, tmax: 1.5}
    fine: {dp: [2.5e-5, 1.25e-5], restart_tmax: 0.3, direct_tmax: 1.5}
    steady: {quantities: [u_centre_x], window: 0.2, rtol: 0.002}
    reference: {kind: steady_value, quantity: u_centre_x, value: 1.25e-5}
    variants:
      - {name: no-ddt, set: ["physics.density_diffusion.model=none"]}
      - {name: molteni, set: ["physics.density_diffusion.model=molteni"]}
