# What each option costs and buys, on the Colagrossi/Marrone dam break
# (config/scenes/dambreak_2d_colagrossi.yaml, H = 0.6 m, to T = t sqrt(g/H) = 5.1) at two dp,
# H/20 and H/30: every variant is the baseline with one option changed. The baseline is mDBC slip 2
# walls with the scene's terms (symplectic, artificial viscosity alpha = 0.02, Fourtakas DDT
# delta = 0.1). The error is the front against the H/400 WCSPH run of TrixiParticles (RMS of x/H
# over T = 0.5..2.25, docs/physics.md §15); cost.tsv also has the P1 pressure's mean and impact
# time. results/options_cost/options.tsv gives each variant's cost and error over the baseline's;
# its timed_stepping_over_baseline comes from step_timing.tsv (every variant's step timed in one
# process, alternated over 20 rounds of 50 steps) times the runs' step counts.
# Run with
#   snakemake --cores 2 --configfile config/studies/options_cost.yaml
threads: 1
vtk: false
studies:
  options_cost:
    scene: config/scenes/dambreak_2d_colagrossi.yaml
    chain: false
    coarse: {dp: 0.03, tmax: 1.25}
    fine: {dp: [0.03, 0.02], direct_tmax: 1.25}
    set:
      - "domain.min=[-0.25, -0.25]"
      - "domain.max=[3.47, 2.0]"
      - "time.output_interval=0.005"
      - "boundary.default.method=mdbc"
      - "boundary.default.slip=2"
    reference: {kind: dambreak_colagrossi, H: 0.6, gauge: p1, measure: front}
    timing: {steps: 50, rounds: 20}
    variants:
      - {name: baseline, set: []}
      - {name: verlet, set: ["time.integrator=verlet"]}
      - {name: ddt_none, set: ["physics.density_diffusion.model=none"]}
      - {name: ddt_molteni, set: ["physics.density_diffusion.model=molteni"]}
      - {name: ddt_fourtakas_full, set: ["physics.density_diffusion.model=fourtakas_full"]}
      - {name: laminar, set: ["physics.viscosity.model=laminar", "physics.viscosity.nu=1.0e-6"]}
      - {name: no_penetration, set: ["boundary.default.no_penetration=true"]}
      - {name: shifting_fickian, set: ["physics.shifting.model=fickian"]}
      - {name: shifting_advanced, set: ["physics.shifting.model=advanced"]}
