$schema: "https://json-schema.org/draft/2020-12/schema"
description: an sphcore study configuration (one or more studies of one scene each)
type: object
additionalProperties: false
required: [studies]
properties:
  threads:
    description: numba threads per simulation job
    type: integer
    minimum: 1
    default: 2
  device:
    description: "where each simulation job steps its particles: cpu, or gpu (one NVIDIA GPU per job, `sphcore run --device gpu`; needs the gpu extra, numba-cuda; docs/gpu.md says which scenes it runs)"
    enum: [cpu, gpu]
    default: cpu
  vtk:
    description: write VTK time series for every run (large; off for studies)
    type: boolean
    default: false
  resources:
    description: "how jobs estimate the memory and time they ask a cluster for (sphcore.study.estimate): particles from the geometry at dp, steps from tmax and the time step at rest"
    type: object
    additionalProperties: false
    default: {}
    properties:
      safety: {description: "factor on both estimates", type: number, minimum: 1, default: 2.0}
      mem_base_mb: {description: "memory of a process before particles (Python, numba, libraries) [MB]", type: number, minimum: 0, default: 600}
      kb_per_particle: {description: "memory per particle [KB] (bench/throughput.py measures about 0.7 at peak)", type: number, exclusiveMinimum: 0, default: 2.0}
      particle_steps_per_s: {description: "throughput per thread (bench/throughput.py measures about 1.8e6)", type: number, exclusiveMinimum: 0, default: 500000.0}
      min_runtime: {description: "shortest runtime asked for [min]", type: number, minimum: 1, default: 5}
  studies:
    description: the studies, by name (used in the results paths)
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [scene, coarse, fine]
      properties:
        scene:
          description: scene YAML, relative to the repository root or absolute
          type: string
        refine:
          description: require every fine dp to be smaller than the coarse dp
          type: boolean
          default: true
        chain:
          description: run the coarse -> initial conditions -> fine restart chain (false - direct runs only)
          type: boolean
          default: true
        coarse:
          description: the coarse run, until steady state (the scene's or the study's `steady` block) or tmax
          type: object
          additionalProperties: false
          required: [dp, tmax]
          properties:
            dp: {description: "coarse particle spacing [m]", type: number, exclusiveMinimum: 0}
            tmax: {description: "longest coarse run [s] (stops earlier when steady)", type: number, exclusiveMinimum: 0}
        fine:
          description: the fine runs
          type: object
          additionalProperties: false
          required: [dp, direct_tmax]
          properties:
            dp: {description: "fine particle spacings [m]", type: array, minItems: 1, uniqueItems: true, items: {type: number, exclusiveMinimum: 0}}
            restart_tmax: {description: "longest fine restart from the coarse state [s] (it stops earlier once steady, by the study's `steady` block)", type: number, exclusiveMinimum: 0, default: 0.2}
            tolerance: {description: "the saving at equal accuracy: each route's cost until the compared monitor stays within this relative tolerance of the direct fine run's steady value", type: number, exclusiveMinimum: 0, default: 0.01}
            direct_tmax: {description: "longest direct fine run from rest [s] (stops earlier when steady)", type: number, exclusiveMinimum: 0}
        ladder:
          description: "a ladder of resolutions: dp of each level [m], each finer than the one before (the first finer than the coarse dp); each level starts from the previous level's steady state (the first from the coarse run's) and runs like the restart (restart_tmax at most, stopping once steady); put the last level at a fine dp to compare it with that dp's direct run and chain"
          type: array
          items: {type: number, exclusiveMinimum: 0}
          uniqueItems: true
          default: []
        set:
          description: scene overrides for every run of the study (KEY=VALUE, as sphcore run --set)
          type: array
          items: {type: string, pattern: "^[^=]+=.*$"}
          default: []
        steady:
          description: steady-state criterion for the study's runs (overrides the scene's; see the scene schema)
          type: object
        reference:
          description: "what the error is measured against"
          type: object
          additionalProperties: false
          default: {kind: none}
          properties:
            kind:
              description: "martin_moyce_front (dam-break front, Martin & Moyce 1952) | steady_value (a monitor's steady value) | startup_profile (the start-up Poiseuille or Couette profile against Morris et al. 1997) | hydrostatic (still water: first wall layer's pressure and the gap) | dambreak_colagrossi (front and P1 wall pressure against H/400 runs) | sloshing (the free-oscillation period of the fluid's centre of mass against linear theory) | none (sphcore.analysis.errors)"
              enum: [martin_moyce_front, steady_value, startup_profile, hydrostatic, dambreak_colagrossi, sloshing, none]
            quantity: {description: "steady_value - the monitor", type: string}
            value: {description: "steady_value - its exact value", type: number}
            flow: {description: "startup_profile - poiseuille (body force, u_ref = F L^2/(8 nu)) or couette (upper plate at u_ref)", enum: [poiseuille, couette], default: poiseuille}
            L: {description: "startup_profile - the channel width [m] (plates at y = 0 and L); sloshing - the tank's length [m]", type: number, exclusiveMinimum: 0}
            nu: {description: "startup_profile - the kinematic viscosity [m^2/s]", type: number, exclusiveMinimum: 0}
            u_ref: {description: "startup_profile - the steady centreline (Poiseuille) or plate (Couette) speed [m/s]", type: number, exclusiveMinimum: 0}
            taus: {description: "startup_profile - the times tau = nu t / L^2 the error is averaged over (default Morris et al.'s 0.0225, 0.045, 0.1125)", type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
            H: {description: "hydrostatic, sloshing - the water depth [m]; dambreak_colagrossi - the column height [m]", type: number, exclusiveMinimum: 0}
            times: {description: "hydrostatic - the times [s] the wall pressure and gap are read at (the error is the last one's)", type: array, minItems: 1, items: {type: number, minimum: 0}}
            margin: {description: "hydrostatic - wall particles this close [m] to the fluid's side ends are left out", type: number, minimum: 0, default: 0.0}
            gauge: {description: "dambreak_colagrossi - the pressure gauge at P1 (6 mm above the floor on the downstream wall)", type: string, default: p1}
            measure: {description: "dambreak_colagrossi - the error the plots show: front (RMS x/H), p1_mean (relative) or impact (T)", enum: [front, p1_mean, impact], default: front}
          allOf:
            - if: {properties: {kind: {const: startup_profile}}}
              then: {required: [L, nu, u_ref]}
            - if: {properties: {kind: {const: hydrostatic}}}
              then: {required: [H, times]}
            - if: {properties: {kind: {const: dambreak_colagrossi}}}
              then: {required: [H]}
            - if: {properties: {kind: {const: sloshing}}}
              then: {required: [L, H]}
        init_from:
          description: "how each remap of the study (coarse to fine, ladder level to the next) is made: the options of sphcore init-from"
          type: object
          additionalProperties: false
          default: {}
          properties:
            mkfluid: {description: "mk of the fluid whose surface is redrawn (null: all fluid)", type: [array, "null"], items: {type: integer, minimum: 0}, minItems: 1, default: null}
            fields: {description: "more per-particle variables of the source to interpolate into the new state (p, vel and rho always are)", type: array, items: {type: string}, uniqueItems: true, default: []}
            kc_limit: {description: "smallest kernel sum for Shepard values; below it hydrostatic pressure and zero velocity", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.2}
        timing:
          description: "time one step of every variant at each dp of the study's routes (fine; coarse and ladder with the chain) in one process, alternated over rounds (results/STUDY/step_timing.tsv, sphcore.study.timing), so that options.tsv gets a stepping-time ratio that machine noise does not swamp (the per-step ratio times the runs' step-count ratio) and chain_saving.tsv a saving at rates measured alone (chain_over_direct_timed: each run's pair interactions at its dp's time per pair)"
          type: object
          additionalProperties: false
          properties:
            steps: {description: "steps per variant and round", type: integer, minimum: 1, default: 50}
            rounds: {description: "timed rounds (after one that loads or compiles the kernels)", type: integer, minimum: 1, default: 20}
            threads: {description: "numba threads of the timing process (1: the rate of the work itself, which another process on the machine changes least; a rate at the simulations' thread count carries each dp's parallel overheads, and beside a busy process how the system shares the cores out)", type: integer, minimum: 1, default: 1}
        variants:
          description: parameter sweep - each variant is a name (used in paths) and its scene overrides
          type: array
          minItems: 1
          default: [{name: base, set: []}]
          items:
            type: object
            additionalProperties: false
            required: [name]
            properties:
              name: {description: "variant name (path component)", type: string, pattern: "^[A-Za-z0-9_.-]+$"}
              set: {description: "scene overrides of this variant", type: array, items: {type: string}, default: []}
