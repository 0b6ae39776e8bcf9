# What accuracy costs, per wall condition: four cases with analytic or H/400 references, each at
# four dp spanning a factor 4 (8 for Poiseuille), with DBC, mDBC slip 1 and mDBC slip 2 walls (the dam break also
# with free-slip mDBC, slip 3), all other terms the scene's. Direct runs only (chain: false); the
# errors come from sphcore.analysis.errors and results/STUDY/convergence.tsv holds the fitted
# order of convergence and cost exponent per wall condition.
#   - Poiseuille start-up (config/scenes/poiseuille_2d.yaml, L = 1 mm, L/10 .. L/80): the
#     L2 error of u(y) against Morris et al. (1997), averaged over tau = 0.0225, 0.045, 0.1125,
#     relative to u_max = F L^2 / (8 nu) = 1.25e-5 m/s;
#   - still water (hydrostatic_tank_2d, narrowed to a 0.9 m square of water, coefsound 10, H/10 .. H/40): the
#     first wall layer's pressure against rho0 g (H + dp/2) and the gap above it, after 1 s and
#     10 s (the error shown: the pressure at 10 s);
#   - the Colagrossi/Marrone dam break (dambreak_2d_colagrossi, H/10 .. H/40, to T = t sqrt(g/H)
#     = 5.1): the front against the H/400 WCSPH run of TrixiParticles (RMS of x/H over T = 0.5 ..
#     2.25, the error shown), the P1 pressure's mean over T = 4..5 against it and De Courcy et al.
#     (2024), and the impact time at P1 (columns in cost.tsv);
#   - free sloshing (sloshing_2d at rest, L = 1 m, depth 0.5 m, the surface tilted by +-5 cm,
#     L/20 .. L/80, 4.8 s: four periods; DBC and mDBC slip 2): the period of the fluid's centre
#     of mass against linear theory's mode 1, T1 = 1.1818 s (|T/T1 - 1| the error, period_s and
#     period_error in cost.tsv).
# Run with
#   snakemake --cores 2 --configfile config/studies/convergence_walls.yaml
threads: 1          # two runs at a time on 2 cores: the small runs do not use 2 threads well
vtk: false
studies:
  walls_poiseuille:
    scene: config/scenes/poiseuille_2d.yaml
    chain: false
    coarse: {dp: 1.0e-4, tmax: 0.12}
    fine: {dp: [1.0e-4, 5.0e-5, 2.5e-5, 1.25e-5], direct_tmax: 0.115}
    set:  # a periodic length of L (0.5 L in the scene): three kernel supports at L/10
      - "domain.max=[1.0e-3, 1.25e-3]"
      - "geometry[0].max=[1.0e-3, 1.0e-3]"
      - "geometry[1].max=[1.0e-3, 1.0e-3]"
      - "time.output_interval=0.0225"
    reference: {kind: startup_profile, flow: poiseuille, L: 1.0e-3, nu: 1.0e-6, u_ref: 1.25e-5}
    variants: &walls
      - {name: dbc, set: ["boundary.default.method=dbc"]}
      - {name: mdbc_slip1, set: ["boundary.default.method=mdbc", "boundary.default.slip=1"]}
      - {name: mdbc_slip2, set: ["boundary.default.method=mdbc", "boundary.default.slip=2"]}
  walls_hydrostatic:
    scene: config/scenes/hydrostatic_tank_2d.yaml
    chain: false
    coarse: {dp: 0.09, tmax: 10.0}
    fine: {dp: [0.09, 0.06, 0.045, 0.0225], direct_tmax: 10.0}
    set:
      - "domain.min=[-0.3, -0.3]"
      - "domain.max=[1.2, 1.3]"
      - "geometry[0].max=[0.9, 1.2]"
      - "geometry[1].max=[0.9, 0.9]"
      - "gauges[0].point=[0.45, 0.45]"
      - "gauges[1].point=[0.45, 0.0]"
      - "gauges[2].point=[0.45]"
      - "fluid.coefsound=10"  # half the steps of the scene's 20: still water needs no more
      - "time.output_interval=0.5"
    reference: {kind: hydrostatic, H: 0.9, times: [1.0, 10.0], margin: 0.15}
    variants: *walls
  walls_dambreak:
    scene: config/scenes/dambreak_2d_colagrossi.yaml
    chain: false
    coarse: {dp: 0.06, tmax: 1.25}
    fine: {dp: [0.06, 0.04, 0.03, 0.015], direct_tmax: 1.25}
    set: ["domain.min=[-0.25, -0.25]", "domain.max=[3.47, 2.0]", "time.output_interval=0.005"]  # room for 3 wall layers at dp 0.06
    reference: {kind: dambreak_colagrossi, H: 0.6, gauge: p1, measure: front}
    variants:
      - {name: dbc, set: ["boundary.default.method=dbc"]}
      - {name: mdbc_slip1, set: ["boundary.default.method=mdbc", "boundary.default.slip=1"]}
      - {name: mdbc_slip2, set: ["boundary.default.method=mdbc", "boundary.default.slip=2"]}
      - {name: mdbc_slip3, set: ["boundary.default.method=mdbc", "boundary.default.slip=3"]}
  walls_sloshing:
    scene: config/scenes/sloshing_2d.yaml
    chain: false
    coarse: {dp: 0.05, tmax: 4.8}
    fine: {dp: [0.05, 0.0333333, 0.025, 0.0125], direct_tmax: 4.8}
    set:  # the tank at rest, the surface tilted by +-5 cm (a dp at the coarsest), four periods
      - "motion=[]"
      - "fluid.coefsound=10"
      - "time.output_interval=0.01"
      - "geometry[1]={type: polygon, role: fluid, vertices: [[0, 0], [1, 0], [1, 0.45], [0, 0.55]]}"
    reference: {kind: sloshing, L: 1.0, H: 0.5}
    variants:  # the scene's walls are mDBC slip 2: each variant sets the whole condition
      - {name: dbc, set: ["boundary.default={method: dbc}"]}
      - {name: mdbc_slip2, set: ["boundary.default={method: mdbc, slip: 2}"]}
