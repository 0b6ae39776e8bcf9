# The coarse-to-fine chain on a flow that passes through (issue: open boundaries): the
# subcritical channel over a bump, config/scenes/channel_obstacle_2d.yaml. The coarse run at
# dp = 0.02 m runs from the uniform start until the reach is steady (fluid volume, inlet level and
# the level over the bump: their means over one seiche period, 6.6 s, within 0.5% of the period's
# before; a range over 2 s stopped the coarse run at 13 s while the seiche still rang), its last
# snapshot becomes the initial condition at dp = 0.01 m (init-from redraws the zones, keeps the
# clock, so the inlet stays in phase, and keeps the mass), and the fine restart runs two
# flow-throughs (2 m at 0.4 m/s, 5 s each: the remap rings the seiche again, and after one the
# level over the crest stood 2.4% from the direct run's), against the direct fine run from the
# uniform start, which runs until it is steady.
# The reference is the level over the bump's crest for a frictionless reach, 0.1447 m (q = u d
# and E = eta + u^2 / 2g conserved, scene header). Run it with
#   snakemake --cores 2 --configfile config/studies/open_channel.yaml
# (about 9 minutes on 2 cores); results/open_channel/ holds the tables and plots.
threads: 2
vtk: false
studies:
  open_channel:
    scene: config/scenes/channel_obstacle_2d.yaml
    coarse: {dp: 0.02, tmax: 30.0}
    fine: {dp: [0.01], restart_tmax: 10.0, direct_tmax: 30.0}
    reference: {kind: steady_value, quantity: eta_bump, value: 0.1447}
    steady: {quantities: [fluid_volume, level_inlet, eta_bump], window: 6.6, rtol: 0.005, test: means, min_time: 4.0}
