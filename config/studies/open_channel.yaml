# The coarse-to-fine chain on a flow that passes through (issue: open boundaries): the
# subcritical channel over a bump, config/scenes/channel_obstacle_2d.yaml. The coarse run at
# dp = 0.02 m runs from the uniform start until the reach is steady (the scene's `steady` block:
# fluid volume, inlet level and the level over the bump), its last snapshot becomes the initial
# condition at dp = 0.01 m (init-from redraws the zones and keeps the clock, so the inlet stays
# in phase), and the fine restart runs one flow-through (2 m at 0.4 m/s, 5 s), against the direct
# fine run from the uniform start, which runs until it is steady.
# The reference is the level over the bump's crest for a frictionless reach, 0.1447 m (q = u d
# and E = eta + u^2 / 2g conserved, scene header). Run it with
#   snakemake --cores 2 --configfile config/studies/open_channel.yaml
# (about 15 minutes on 2 cores); results/open_channel/ holds the tables and plots.
threads: 2
vtk: false
studies:
  open_channel:
    scene: config/scenes/channel_obstacle_2d.yaml
    coarse: {dp: 0.02, tmax: 30.0}
    fine: {dp: [0.01], restart_tmax: 5.0, direct_tmax: 30.0}
    reference: {kind: steady_value, quantity: eta_bump, value: 0.1447}
    steady: {quantities: [fluid_volume, level_inlet, eta_bump], window: 2.0, rtol: 0.02, min_time: 4.0}
