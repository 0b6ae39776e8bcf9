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
  vtk:
    description: write VTK time series for every run (large; off for studies)
    type: boolean
    default: false
  resources:
    description: "how jobs estimate the memory and time they ask a cluster for (sphcore.estimate): particles from the geometry at dp, steps from tmax and the time step at rest"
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
            restart_tmax: {description: "duration of the fine restart from the coarse state [s]", type: number, exclusiveMinimum: 0, default: 0.2}
            direct_tmax: {description: "longest direct fine run from rest [s] (stops earlier when steady)", type: number, exclusiveMinimum: 0}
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
            kind: {description: "martin_moyce_front (dam-break front, Martin & Moyce 1952) | steady_value (a monitor's steady value) | none", enum: [martin_moyce_front, steady_value, none]}
            quantity: {description: "steady_value - the monitor", type: string}
            value: {description: "steady_value - its exact value", type: number}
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
