# JSON-schema (2020-12) of an sphcore scene. Units SI. Every key has a one-line description;
# keys with a `default` may be left out. Unknown keys are errors.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: sphcore scene
type: object
additionalProperties: false
required: [dim, dp, domain, geometry, time]
$defs:
  vec:
    description: a point or vector, one number per dimension
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 3
  mk:
    description: the shape's mk number (groups particles for boundary conditions and outputs)
    type: integer
    minimum: 0
    default: 0
  role:
    description: what the shape's particles are
    enum: [fluid, boundary]
  layers:
    description: number of boundary particle layers (null = enough for the kernel, ceil(2h/dp))
    type: [integer, "null"]
    minimum: 1
    default: null
  velocity:
    description: initial velocity of the shape's fluid particles [m/s]
    $ref: "#/$defs/vec"
  condition:
    description: a boundary condition
    type: object
    additionalProperties: false
    properties:
      mk: {description: "the boundary mk this condition is for", type: array, minItems: 1, items: {type: integer, minimum: 0}}
      method: {description: "dbc (dynamic boundary condition) | mdbc (modified DBC, English et al. 2022)", enum: [dbc, mdbc], default: dbc}
      slip: {description: "mdbc only: 1 density extrapolated, wall velocity | 2 no-slip | 3 free slip | 11 pressure clone with wall velocity", enum: [1, 2, 3, 11], default: 1}
      no_penetration: {description: "mdbc slip 2, 3, 11 only: correct the normal velocity of fluid about to cross the wall", type: boolean, default: false}
properties:
  name:
    description: name of the scene (defaults to the file name)
    type: string
  description:
    description: free text shown by `sphcore info`
    type: string
  dim:
    description: number of space dimensions (2D uses x, y with gravity along -y; 3D x, y, z)
    enum: [2, 3]
  dp:
    description: initial particle spacing [m]
    type: number
    exclusiveMinimum: 0
  domain:
    description: the simulated box; fluid leaving it is excluded
    type: object
    additionalProperties: false
    required: [min, max]
    properties:
      min: {$ref: "#/$defs/vec", description: "lower corner of the domain [m]"}
      max: {$ref: "#/$defs/vec", description: "upper corner of the domain [m]"}
      periodic:
        description: axes with periodic boundaries
        type: array
        items: {enum: [x, y, z]}
        uniqueItems: true
        default: []
  fluid:
    description: fluid properties and equation of state
    type: object
    additionalProperties: false
    default: {}
    properties:
      rho0: {description: "reference density [kg/m^3]", type: number, exclusiveMinimum: 0, default: 1000.0}
      gamma: {description: "Tait exponent [-]", type: number, exclusiveMinimum: 0, default: 7.0}
      coefsound: {description: "c0 = coefsound sqrt(g hswl) when c0 is not given [-]", type: number, exclusiveMinimum: 0, default: 20.0}
      c0: {description: "speed of sound [m/s] (null: from coefsound)", type: [number, "null"], exclusiveMinimum: 0, default: null}
      hswl: {description: "still-water height for c0 [m] (null: height of the fluid)", type: [number, "null"], exclusiveMinimum: 0, default: null}
      gravity: {description: "gravity [m/s^2] (default: -9.81 along the last axis)", $ref: "#/$defs/vec"}
  sph:
    description: SPH discretisation
    type: object
    additionalProperties: false
    default: {}
    properties:
      kernel: {description: "smoothing kernel", enum: [wendland, cubic], default: wendland}
      coefh: {description: "h = coefh sqrt(dim) dp (DualSPHysics default 0.866025)", type: number, exclusiveMinimum: 0, default: 0.866025}
      tensile_correction: {description: "Monaghan tensile correction (cubic kernel only)", type: boolean, default: false}
  physics:
    description: the terms simulated; a term that is off is never computed
    type: object
    additionalProperties: false
    default: {}
    properties:
      viscosity:
        description: viscous term of the momentum equation
        type: object
        additionalProperties: false
        default: {}
        properties:
          model: {description: "none | artificial (Monaghan) | laminar (Lo & Shao)", enum: [none, artificial, laminar], default: artificial}
          alpha: {description: "artificial viscosity coefficient [-]", type: number, minimum: 0, default: 0.01}
          nu: {description: "kinematic viscosity for laminar [m^2/s]", type: number, minimum: 0, default: 1.0e-6}
      density_diffusion:
        description: density diffusion term of the continuity equation
        type: object
        additionalProperties: false
        default: {}
        properties:
          model: {description: "none | molteni | fourtakas | fourtakas_full", enum: [none, molteni, fourtakas, fourtakas_full], default: fourtakas}
          delta: {description: "DDT coefficient [-]", type: number, minimum: 0, default: 0.1}
      shifting:
        description: >-
          particle shifting: moves fluid particles down the gradient of the particle concentration so that they
          stay evenly spread. fickian (Lind et al. 2012): cheap, scales with |v| so it does nothing where the
          flow stagnates; advanced (DualSPHysics ShiftingAdv, after Sun et al.): shifts only tangentially near a
          free surface and never in the splash, for free-surface flows and impacts, and, with a larger
          coefficient and free_surface_threshold 0, for internal flows with stagnation points. Off (none) is
          never computed. Figures in README, section Particle shifting.
        type: object
        additionalProperties: false
        default: {}
        properties:
          model: {description: "none | fickian (Lind et al. 2012, DualSPHysics' Shifting) | advanced (Sun et al. 2017, 2019, after DualSPHysics 5.4's ShiftingAdv; unlike DualSPHysics, which leaves free-surface particles unshifted without ale, it shifts them along the surface)", enum: [none, fickian, advanced], default: none}
          coefficient: {description: "A of the shift, negative (null: -2 for fickian, -0.01 for advanced) [-]", type: [number, "null"], exclusiveMaximum: 0, default: null}
          free_surface_threshold: {description: "div r below which a particle counts as on the free surface: fickian scales its shift down to 0 there, advanced shifts tangentially (null: 1.5 / 2.75 fickian, 1.7 / 2.75 advanced in 2D / 3D; 0: no free-surface treatment) [-]", type: [number, "null"], minimum: 0, default: null}
          particles: {description: "which fluid particles are shifted: all | away_from_walls (none with a wall neighbour) | away_from_fixed_walls (none with a fixed-wall neighbour)", enum: [all, away_from_walls, away_from_fixed_walls], default: all}
          neighbours: {description: "which neighbours count in the concentration gradient: fluid | fluid_and_walls", enum: [fluid, fluid_and_walls], default: fluid_and_walls}
          correction: {description: "what the shift changes besides the positions: none (DualSPHysics) | taylor (Lind et al. 2012: a shifted particle's velocity and density corrected by dr . grad, so that a shift across a shear layer moves no momentum) | volume (the continuity term of the ALE correction of Sun et al. 2019, dr . grad rho in the continuum; its pair sum lowers the density of particles shifted towards a wall); one more neighbour pass; not with ale", enum: [none, taylor, volume], default: none}
          hold_volume: {description: "hold the fluid volume sum m/rho: each step, a uniform density rate -k rho removes the net volume rate of all density rates. In a closed or periodic channel the shift lets the continuity density drift from the volume the particles fill (cylinder_wake_2d: -0.7% with the volume correction, +4.8% without, over 5 s), and the pressure level with it. For a fluid that fills its domain, whose pressure level is arbitrary: with a free surface, which fixes the level, the uniform rate would move the surface pressure off zero; not with open boundaries", type: boolean, default: false}
          ale: {description: "the ALE correction terms of the shifting velocity in the continuity and momentum equations (Sun et al. 2019): advanced - in the pair loop, its shift being computed before the step; fickian - in one more neighbour pass once the shift is known. Without them a shift spreads the particles further apart than m/rho says wherever a free surface or an opening pins the pressure (dambreak_2d after 4 s: the water 12% (fickian) and 36% (advanced) taller; docs/shifting.md)", type: boolean, default: false}
      body_force:
        description: "extra acceleration on the fluid [m/s^2], e.g. the driving force of a channel (not part of the hydrostatics)"
        $ref: "#/$defs/vec"
  geometry:
    description: shapes drawn at dp, in order; each gives fluid or boundary particles with an mk
    type: array
    minItems: 1
    items:
      type: object
      required: [type]
      properties:
        type: {description: "box | fillbox | circle | cylinder | polygon | mesh", enum: [box, fillbox, circle, cylinder, polygon, mesh]}
      allOf:
        - if: {properties: {type: {const: box}}}
          then:
            additionalProperties: false
            required: [type, role, min, max]
            properties:
              type: true
              role: {$ref: "#/$defs/role"}
              mk: {$ref: "#/$defs/mk"}
              min: {$ref: "#/$defs/vec", description: "lower corner [m]: the fluid/wall interface for walls"}
              max: {$ref: "#/$defs/vec", description: "upper corner [m]"}
              hollow: {description: "boundary only: walls of `layers` layers outside the box on `faces` (false: a solid block)", type: boolean, default: false}
              faces: {description: "faces with walls of a hollow box", type: array, items: {enum: [xmin, xmax, ymin, ymax, zmin, zmax]}, uniqueItems: true}
              layers: {$ref: "#/$defs/layers"}
              velocity: {$ref: "#/$defs/velocity"}
        - if: {properties: {type: {const: fillbox}}}
          then:
            additionalProperties: false
            required: [type, seed, min, max]
            properties:
              type: true
              role: {const: fluid, description: "fillboxes make fluid"}
              mk: {$ref: "#/$defs/mk"}
              seed: {$ref: "#/$defs/vec", description: "a point inside the region to fill [m]"}
              min: {$ref: "#/$defs/vec", description: "lower corner of the box the fill stays in [m]"}
              max: {$ref: "#/$defs/vec", description: "upper corner of the box the fill stays in [m]"}
              velocity: {$ref: "#/$defs/velocity"}
        - if: {properties: {type: {enum: [circle, cylinder]}}}
          then:
            additionalProperties: false
            required: [type, role, center, radius]
            properties:
              type: true
              role: {$ref: "#/$defs/role"}
              mk: {$ref: "#/$defs/mk"}
              center: {$ref: "#/$defs/vec", description: "centre [m] (cylinder: of its lower end)"}
              radius: {description: "radius of the interface [m]", type: number, exclusiveMinimum: 0}
              length: {description: "cylinder only: length along its axis [m]", type: number, exclusiveMinimum: 0}
              axis: {description: "cylinder only: axis direction", enum: [x, y, z], default: z}
              inside: {description: "boundary only: true = walls around fluid inside the circle, false = a solid obstacle", type: boolean, default: false}
              layers: {$ref: "#/$defs/layers"}
              velocity: {$ref: "#/$defs/velocity"}
        - if: {properties: {type: {const: mesh}}}
          then:
            additionalProperties: false
            required: [type, role, file]
            properties:
              type: true
              role: {$ref: "#/$defs/role"}
              mk: {$ref: "#/$defs/mk"}
              file: {description: "3D only: a closed surface mesh (STL, OBJ, VTK, ... read by pyvista), relative to the scene file; it is the interface", type: string}
              inside: {description: "boundary only: true = walls around fluid inside the surface (a container), false = a solid body", type: boolean, default: false}
              layers: {$ref: "#/$defs/layers"}
              velocity: {$ref: "#/$defs/velocity"}
        - if: {properties: {type: {const: polygon}}}
          then:
            additionalProperties: false
            required: [type, role, vertices]
            properties:
              type: true
              role: {$ref: "#/$defs/role"}
              mk: {$ref: "#/$defs/mk"}
              vertices: {description: "2D only: the corners [m], in order", type: array, minItems: 3, items: {$ref: "#/$defs/vec"}}
              layers: {$ref: "#/$defs/layers"}
              conformal: {description: "boundary only: draw the layers along the outline, (k + 1/2) dp inside its edges and about dp apart, instead of on the lattice (where a slope leaves a staircase up to 1.5 dp below its interface)", type: boolean, default: false}
              velocity: {$ref: "#/$defs/velocity"}
  boundary:
    description: "boundary condition per mkbound: `default` for every boundary mk not named, and any number of named entries {mk: [...], method, ...}"
    type: object
    default: {}
    properties:
      default:
        description: condition of every boundary mk not named otherwise
        $ref: "#/$defs/condition"
        default: {}
    additionalProperties:
      description: a named condition for the listed boundary mk
      allOf:
        - $ref: "#/$defs/condition"
        - required: [mk]
  motion:
    description: prescribed motion of boundary mk (their particles become moving walls)
    type: array
    default: []
    items:
      type: object
      required: [mk, type]
      properties:
        type: {description: "linear (constant velocity) | sinusoidal (translation) | rotation (sinusoidal angle about an axis) | table (displacement over time)", enum: [linear, sinusoidal, rotation, table]}
        mk: {description: "boundary mk that move together", type: array, minItems: 1, items: {type: integer, minimum: 0}}
      allOf:
        - if: {properties: {type: {const: linear}}}
          then:
            additionalProperties: false
            required: [mk, type, velocity]
            properties:
              type: true
              mk: true
              velocity: {$ref: "#/$defs/vec", description: "constant velocity [m/s]"}
        - if: {properties: {type: {const: sinusoidal}}}
          then:
            additionalProperties: false
            required: [mk, type, amplitude, frequency]
            properties:
              type: true
              mk: true
              amplitude: {$ref: "#/$defs/vec", description: "displacement amplitude A [m]: x = x0 + A sin(2 pi f t + phase)"}
              frequency: {description: "f [Hz]", type: number, exclusiveMinimum: 0}
              phase: {description: "phase [rad]", type: number, default: 0.0}
        - if: {properties: {type: {const: rotation}}}
          then:
            additionalProperties: false
            required: [mk, type, center, amplitude, frequency]
            properties:
              type: true
              mk: true
              center: {$ref: "#/$defs/vec", description: "a point of the rotation axis [m]"}
              axis: {description: "3D only: direction of the rotation axis (2D rotates about z)", type: array, items: {type: number}, minItems: 3, maxItems: 3}
              amplitude: {description: "angle amplitude [rad]: theta = amplitude sin(2 pi f t + phase), anticlockwise about the axis", type: number}
              frequency: {description: "f [Hz]", type: number, exclusiveMinimum: 0}
              phase: {description: "phase [rad]", type: number, default: 0.0}
        - if: {properties: {type: {const: table}}}
          then:
            additionalProperties: false
            required: [mk, type, time, displacement]
            properties:
              type: true
              mk: true
              time: {description: "increasing times [s]; before the first and after the last the displacement is held", type: array, minItems: 2, items: {type: number}}
              displacement: {description: "displacement from the initial position at each time [m], one vector per time (linear in between)", type: array, minItems: 2, items: {$ref: "#/$defs/vec"}}
  open_boundaries:
    description: >-
      inflow and outflow zones (Tafuni et al. 2018, DualSPHysics inout zones): layers of buffer particles behind
      an opening, with imposed or extrapolated velocity and density. Buffer particles that cross the opening
      become fluid and new ones appear behind them; fluid that enters a zone becomes buffer (or is removed) and
      leaves at its back. README, section Open boundaries.
    type: object
    additionalProperties: false
    required: [zones]
    properties:
      extrapolation: {description: "how extrapolated values are taken from the fluid at the buffer's ghost node (mirrored across the opening): shepard (zeroth order, DualSPHysics' default) | first_order (the corrected interpolation of mDBC where its matrix allows, else Shepard)", enum: [shepard, first_order], default: shepard}
      capacity: {description: "particle slots per zone (null: twice its buffer particles, plus 1.25 times the initial fluid count for a zone with an inflow, and for an extrapolated one where another zone's imposed velocity flows out); every particle a zone creates takes one of its slots, freed when that particle leaves the run", type: [integer, "null"], minimum: 1, default: null}
      time_origin: {description: "added to the run's time in time series [s] (null: 0, or the source time of an initial condition from another run)", type: [number, "null"], default: null}
      zones:
        description: the zones, each with a distinct name and mk
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [name, mk, box, direction]
          properties:
            name: {description: "the zone's name, used in monitors (inflow_NAME, ...)", type: string, pattern: "^[A-Za-z_][A-Za-z0-9_]*$"}
            mk: {description: "mk of the particles the zone creates (tags water by where it entered; distinct from every shape's mk)", type: integer, minimum: 0}
            box:
              description: "the buffer region: its face on the fluid side is the opening (the plane the fluid crosses), its lateral extent the opening's; it must be at least layers x dp deep"
              type: object
              additionalProperties: false
              required: [min, max]
              properties:
                min: {$ref: "#/$defs/vec", description: "lower corner [m]"}
                max: {$ref: "#/$defs/vec", description: "upper corner [m]"}
            direction: {description: "the inward normal of the opening, from the buffer into the fluid", enum: ["+x", "-x", "+y", "-y", "+z", "-z"]}
            layers: {description: "buffer layers (null: enough for the kernel, ceil(2h/dp); fewer is an error)", type: [integer, "null"], minimum: 1, default: null}
            velocity:
              description: "the buffer's velocity, u along the inward normal (u > 0 flows in)"
              type: object
              additionalProperties: false
              default: {}
              properties:
                mode: {description: "fixed (u = value) | profile (across the opening) | series (u(t), times a profile's shape when one is given) | discharge (uniform u = discharge / wetted opening) | extrapolated (from the fluid)", enum: [fixed, profile, series, discharge, extrapolated], default: extrapolated}
                value: {description: "fixed: u [m/s]", type: number, default: 0.0}
                profile:
                  description: "profile: u across the opening, along one lateral axis"
                  type: object
                  additionalProperties: false
                  required: [axis, type]
                  properties:
                    axis: {description: "the lateral axis the profile varies along", enum: [x, y, z]}
                    type: {description: "parabolic (peak at the middle of range, 0 at its ends and outside) | table (linear between coords; held beyond)", enum: [parabolic, table]}
                    range: {description: "parabolic: [a, b], where u is 0 [m]", type: array, items: {type: number}, minItems: 2, maxItems: 2}
                    peak: {description: "parabolic: u at (a + b)/2 [m/s]", type: number}
                    coords: {description: "table: positions along axis [m], increasing", type: array, items: {type: number}, minItems: 2}
                    values: {description: "table: u at coords [m/s]", type: array, items: {type: number}, minItems: 2}
                series:
                  description: "series: u(t), linear between the times, held outside them; inline (time, value) or a CSV file of two columns time,u"
                  type: object
                  additionalProperties: false
                  properties:
                    time: {description: "times [s], increasing", type: array, items: {type: number}, minItems: 1}
                    value: {description: "u at those times [m/s] (with a profile: its peak or largest value)", type: array, items: {type: number}, minItems: 1}
                    file: {description: "CSV with a header line and columns time [s], u [m/s] (relative to the scene file)", type: string}
                discharge: {description: "discharge: the volume flux in [m^2/s in 2D, m^3/s in 3D]", type: number}
                project_normal: {description: "extrapolated: keep only the component along the normal", type: boolean, default: true}
            density:
              description: the buffer's density
              type: object
              additionalProperties: false
              default: {}
              properties:
                mode: {description: "fixed (the density of `pressure`) | hydrostatic (rho0 |g| depth below the zone's free surface, plus initial.pressure, as the fluid) | extrapolated (from the fluid)", enum: [fixed, hydrostatic, extrapolated], default: extrapolated}
                pressure: {description: "fixed: the pressure [Pa]", type: number, default: 0.0}
            surface:
              description: the free surface over the zone (none in a closed duct)
              type: object
              additionalProperties: false
              default: {}
              properties:
                mode: {description: "none | fixed (at `level`) | series (level(t)) | calculated (the fluid's surface 4h to 6h inside the opening, measured every step, plus `offset`; horizontal normals only) | absorbing (an outlet that lets long waves out, Flather's radiation condition: `level` - (w - w_mean) sqrt(d/g), w the buffer's mean velocity along the inward normal, d the depth at `level`, w_mean the `discharge`'s or w's running mean over `relax`; needs an extrapolated velocity and a horizontal normal)", enum: [none, fixed, series, calculated, absorbing], default: none}
                level: {description: "fixed: the surface elevation [m] along the vertical (last) axis; absorbing: its mean; calculated: its value before the first measurement (null: the buffers are drawn up to the box's top)", type: [number, "null"], default: null}
                discharge: {description: "absorbing: the mean outflow through the opening [m^2/s in 2D, m^3/s in 3D], e.g. the inlet's discharge; it sets the mean of w, -discharge / (d x the opening's width) (null: w's running mean over `relax`)", type: [number, "null"], minimum: 0, default: null}
                relax: {description: "absorbing without a discharge: the time over which the mean of w is taken [s], longer than the waves it should absorb (a wave of period T leaves a part of about T / (2 pi relax) reflected); the mean state settles over about this time", type: number, exclusiveMinimum: 0, default: 30.0}
                series:
                  description: "series: the level(t), linear between the times, held outside them; inline (time, value) or a CSV file of two columns time,level"
                  type: object
                  additionalProperties: false
                  properties:
                    time: {description: "times [s], increasing", type: array, items: {type: number}, minItems: 1}
                    value: {description: "the level at those times [m]", type: array, items: {type: number}, minItems: 1}
                    file: {description: "CSV with a header line and columns time [s], level [m] (relative to the scene file)", type: string}
                offset: {description: "calculated: added to the measured surface (the height where the fluid's kernel sum falls to 0.4 in 2D, 0.5 in 3D, less what that reads over a flat lattice surface) [m]", type: number, default: 0.0}
                remove_above: {description: "buffer particles above the surface are removed", type: boolean, default: true}
            refill: {description: "simple (a buffer particle that crosses the opening leaves a new one W = layers dp behind it) | surface (the same, only below the zone's surface) | advanced (DualSPHysics' third mode: each step every column of the opening's dp lattice below the surface is topped up from behind, a dp behind its last particle, so a buffer that drained fills again) | auto (surface when the zone has one, else simple)", enum: [auto, simple, surface, advanced], default: auto}
            entering_fluid: {description: "what happens to fluid that enters the zone: convert (becomes buffer, outlets) | remove | keep (left alone) | auto (remove when the imposed velocity never flows out and somewhere flows in, else convert); remove and keep are refused where fluid can leave through the zone (its velocity extrapolated or outward somewhere)", enum: [auto, convert, remove, keep], default: auto}
  initial:
    description: initial state
    type: object
    additionalProperties: false
    default: {}
    properties:
      density: {description: "hydrostatic (per fluid column, through the EOS) | uniform (rho0)", enum: [hydrostatic, uniform], default: hydrostatic}
      pressure: {description: "a background pressure added to that of `density` [Pa], e.g. the pressure of an outlet that keeps a flow's pressure positive", type: number, default: 0.0}
      remap_surface: {description: "init-from into this scene: how the free surface is redrawn at the new dp: nearest (each column to its nearest row; a flat surface stays flat) | keep_mass (then free columns gain or lose their top row, those rounded furthest first, until the fluid has the previous mass to a particle: for flows whose level the volume sets, such as a reach between open boundaries)", enum: [nearest, keep_mass], default: nearest}
      flow:
        description: an analytic flow imposed on the fluid at t = 0 (its velocity, and its pressure added to that of `density`)
        type: [object, "null"]
        default: null
        additionalProperties: false
        required: [type, speed, length]
        properties:
          type: {description: "taylor_green: the 2D vortex u = -U cos(2 pi x/L) sin(2 pi y/L), v = U sin(2 pi x/L) cos(2 pi y/L), p = -rho0 U^2 (cos(4 pi x/L) + cos(4 pi y/L))/4 | open_channel: the laminar layer of depth L on a bed at y = 0, u = U (2 y/L - (y/L)^2), U at the surface", enum: [taylor_green, open_channel]}
          speed: {description: "U [m/s]", type: number, exclusiveMinimum: 0}
          length: {description: "L: taylor_green, the period of the flow along x and y; open_channel, the depth [m]", type: number, exclusiveMinimum: 0}
  time:
    description: time controls
    type: object
    additionalProperties: false
    required: [tmax]
    properties:
      tmax: {description: "simulated time [s] at which the run ends (a run from an initial state continues its source's clock)", type: number, exclusiveMinimum: 0}
      duration: {description: "or: how long to run [s] from where the run starts (a restart from an initial state at t0 ends at t0 + duration); null: until tmax", type: [number, "null"], exclusiveMinimum: 0, default: null}
      output_interval: {description: "time between snapshots [s] (null: tmax/50)", type: [number, "null"], exclusiveMinimum: 0, default: null}
      cfl: {description: "CFL number of the variable time step", type: number, exclusiveMinimum: 0, maximum: 1, default: 0.2}
      integrator: {description: "symplectic | verlet", enum: [symplectic, verlet], default: symplectic}
      verlet_steps: {description: "Verlet uses the Euler form every this many steps", type: integer, minimum: 1, default: 40}
      dt_min_coef: {description: "smallest dt = dt_min_coef min(h/c0, 0.125 h^2/nu) (smaller ones are raised and counted)", type: number, exclusiveMinimum: 0, default: 0.05}
  exclusion:
    description: limits beyond which a fluid particle is excluded
    type: object
    additionalProperties: false
    default: {}
    properties:
      rho_min: {description: "lowest density [kg/m^3] (null: 0.7 rho0)", type: [number, "null"], default: null}
      rho_max: {description: "highest density [kg/m^3] (null: 1.3 rho0)", type: [number, "null"], default: null}
  gauges:
    description: quantities measured at every output and written to monitors.nc
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [name, type]
      properties:
        name: {description: "variable name in monitors.nc", type: string, pattern: "^[A-Za-z_][A-Za-z0-9_]*$"}
        type: {description: "pressure | velocity (at a point) | elevation (free surface at x or (x, y)) | front (largest coordinate of the fluid along an axis) | force (the force the run's fluid exerts on the boundary particles of mk, pressure, tensile and viscous, NAME_x, NAME_y(, NAME_z) [N, N/m in 2D])", enum: [pressure, velocity, elevation, front, force]}
        mk: {description: "force: the boundary mk of the body", type: array, minItems: 1, items: {type: integer, minimum: 0}}
        point: {type: array, items: {type: number}, minItems: 1, maxItems: 3, description: "pressure/velocity: the point [m]; elevation: the column's horizontal position [m] (1 number in 2D, 2 in 3D)"}
        axis: {description: "front: the axis", enum: [x, y, z], default: x}
        reference_pressure: {description: "force: also write NAME_relative_x, ... , the force of the pressures relative to this one [Pa] (e.g. the scene's initial.pressure). In the continuum a uniform pressure gives no force on a closed body; the run's pair sum over a disordered fluid does not cancel it, and NAME_x - NAME_relative_x is that part", type: [number, "null"], default: null}
        kclimit: {description: "smallest kernel sum for a valid point value (else NaN)", type: number, minimum: 0, default: 0.5}
        of: {description: "pressure/velocity: interpolate the fluid, or the boundary particles (the wall's own pressure; meaningful with mDBC walls)", enum: [fluid, boundary], default: fluid}
  steady:
    description: "stop the run once it is steady: every listed monitor varies by at most rtol (relative to its mean, or atol) over the last `window` seconds (test range), or its means over the last two windows differ by at most that (test means)"
    type: object
    additionalProperties: false
    required: [quantities]
    properties:
      quantities: {description: "monitors.nc variables to watch (kinetic_energy, max_speed, a gauge name, ...)", type: array, minItems: 1, items: {type: string}}
      test: {description: "range (max - min over the last window) | means (the change of the mean from the window before the last to the last: for flows steady only in the mean, whose monitors are noisy or periodic; it needs two windows of the run)", enum: [range, means], default: range}
      window: {description: "time window [s] over which they must hold", type: number, exclusiveMinimum: 0, default: 0.5}
      rtol: {description: "largest (max - min) / |mean| over the window (range), or |change of the mean| / |mean| (means)", type: number, exclusiveMinimum: 0, default: 0.01}
      atol: {description: "or largest max - min over the window (range) or change of the mean (means), in the quantity's units (0: off)", type: number, minimum: 0, default: 0.0}
      min_time: {description: "no detection before this time [s]", type: number, minimum: 0, default: 0.0}
  checkpoint:
    description: HDF5 checkpoints for --resume (also written on SIGTERM / SIGINT)
    type: object
    additionalProperties: false
    default: {}
    properties:
      every_steps: {description: "every this many steps (0: off)", type: integer, minimum: 0, default: 0}
      every_seconds: {description: "every this many wall-clock seconds (0: off)", type: number, minimum: 0, default: 600}
  output:
    description: what is written
    type: object
    additionalProperties: false
    default: {}
    properties:
      vtk: {description: "write a VTK time series (.pvd + one .vtp per snapshot)", type: boolean, default: true}
      precision: {description: "floating-point type of the snapshots' pos, vel, rho and p in state.nc: float64 (exact) or float32 (half the size, for large 3D runs; the checkpoint keeps the exact state for --resume)", enum: [float64, float32], default: float64}
      compress: {description: "zlib-compress the snapshots in state.nc (smaller, slower to write)", type: boolean, default: false}
