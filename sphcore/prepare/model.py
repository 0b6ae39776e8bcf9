"""The numerical model of a scene: constants (h, c0, B), the enabled terms, grid and limits.

Everything the time loop needs is decided here, before it starts: each physics term is a
namedtuple when the scene switches it on and None when it is off (the effects rule: a term that is off is never computed).
"""

import math
from dataclasses import dataclass

import numpy as np

from sphcore.config.scene import Scene, SceneError
from sphcore.core.codes import FLUID, holds_particle
from sphcore.core.integrators import Limits
from sphcore.core.kernels import evaluate, make_kernel
from sphcore.core.neighbours import Grid, make_grid
from sphcore.core.state import State
from sphcore.openbc.pool import add_zones
from sphcore.physics.density_diffusion import ddt_name, make_ddt
from sphcore.physics.eos import Tait, density, hydrostatic_density, make_tait, pressure
from sphcore.physics.flows import FLOWS
from sphcore.physics.forces import Terms
from sphcore.physics.shift_corrections import CORRECTION
from sphcore.physics.shifting import make_shifting
from sphcore.physics.tensile import Tensile
from sphcore.physics.viscosity import Laminar, make_viscosity
from sphcore.prepare.particles import build_particles
from sphcore.walls.conditions import uses_mdbc

MAX_MOVE = 0.9  # a fluid particle moving further than this many kernel supports (2h cells) in one step is excluded
# cells per kernel support along x, y, z (core/neighbours.py): in 3D cells a third of 2h along x
# visit 23% fewer candidates (the pair loop's scan is 60% of it there) for 3x the cells' ranges;
# in 2D the ranges of the larger empty domain cost what the scan saves (bench/README.md)
CELL_DIV = {2: (1, 1, 1), 3: (3, 1, 1)}
SURFACE_OFFSET = 0.5  # the free surface lies dp/2 above the top particle of a column
TENSILE_Q_REF = 1.5  # the tensile correction's reference spacing is h / 1.5 (dp when h = 1.5 dp)


@dataclass(kw_only=True)
class Model:
    scene: Scene
    dim: int
    dp: float  # [m]
    h: float  # [m]
    c0: float  # [m/s]
    hswl: float  # [m]
    eos: Tait
    kernel: tuple
    visc: tuple | None
    ddt: tuple | None
    tensile: tuple | None
    grid: Grid
    limits: Limits
    dt_min: float  # [s] floor: dt_min_coef x the smallest limit at rest (h/c0, viscous)
    dt_visc: float  # [s] viscous stability limit (inf without laminar viscosity)
    mass: float  # particle mass rho0 dp^dim [kg]
    mdbc: bool = False  # some mkbound uses mDBC (walls/model.py)
    moving: bool = False  # some boundary mk has a prescribed motion
    shifting: tuple | None = None  # physics/shifting.py: Fickian, Advanced or None

    def pair_terms(self, walls=None, shift=None) -> Terms:
        """The terms of the pair loop, with the wall term of this step (None for DBC walls) and
        the shifting term (shifting.pair_term)."""
        return Terms(self.kernel, self.visc, self.ddt, self.tensile, walls, shift)

    def term_names(self) -> dict:
        """The enabled terms by name (what the run computes), for outputs and reports."""
        return {
            "kernel": type(self.kernel).__name__,
            "viscosity": type(self.visc).__name__ if self.visc else "none",
            "density_diffusion": ddt_name(self.ddt) if self.ddt else "none",
            "tensile_correction": "on" if self.tensile else "off",
            "mdbc": "on" if self.mdbc else "off",
            "moving_boundaries": "on" if self.moving else "off",
            "shifting": shifting_name(self.shifting),
            "open_boundaries": ", ".join(z.name for z in self.scene.zones) or "none",
        }


def shifting_name(shifting) -> str:
    """The shifting model's name with its options: none, fickian, advanced, +ale, +taylor, +volume, +hold."""
    if shifting is None:
        return "none"
    correction = {v: k for k, v in CORRECTION.items()}[shifting.correction]
    extras = ("+ale" if shifting.ale else "") + ("" if correction == "none" else f"+{correction}")
    return type(shifting).__name__.lower() + extras + ("+hold" if shifting.hold_volume else "")


def fluid_height(pos, kind, dim, dp):
    """Height of the fluid [m]: top of the highest minus bottom of the lowest fluid particle."""
    z = pos[kind == FLUID, dim - 1]
    return float(z.max() - z.min() + dp)


def make_model(scene: Scene, pos, kind, hswl=None) -> Model:
    """Derive the model from a scene and its particles (their fluid height is hswl unless the
    scene or the caller gives it: a continued run keeps the hswl of its start)."""
    dim, dp = scene.dim, scene.dp
    h = scene.h
    g = np.array(scene.gravity)
    hswl = scene.hswl_given or hswl or fluid_height(pos, kind, dim, dp)
    if scene.c0_given:
        c0 = float(scene.c0_given)
    else:
        c0 = scene.coefsound * math.sqrt(np.linalg.norm(g) * hswl)
    eos = make_tait(scene.rho0, c0, scene.gamma)
    kernel = make_kernel(scene.kernel, h, dim)
    visc = make_viscosity(scene.viscosity, c0, h)
    ddt = make_ddt(scene.density_diffusion, h, c0, eos, g)
    tensile = None
    if scene.tensile:  # Monaghan (2000): f_ab = W(r) / W(dp'), dp' = h / 1.5 as in DualSPHysics
        w_ref = float(evaluate(kernel, np.array([h / TENSILE_Q_REF]))[0][0])
        tensile = Tensile(1.0 / w_ref)
    lo, hi = np.array(scene.domain_min), np.array(scene.domain_max)
    # 2D: the grid is one cell thick in z
    try:
        grid = make_grid(lo, hi, 2.0 * h, scene.periodic, CELL_DIV[dim])
    except ValueError as e:
        raise SceneError(scene.source, "domain.periodic", str(e)) from None
    period = np.array(grid.period)
    g_body = g + np.array(scene.body_force)  # the imposed acceleration g*
    max_move = MAX_MOVE * float(np.min((grid.cs * grid.div)[:dim]))
    limits = Limits(g_body, lo, hi, period, scene.rho0, scene.exclusion.rho_min, scene.exclusion.rho_max, max_move)
    dt_visc = 0.125 * h * h / (visc.nu4 / 4.0) if isinstance(visc, Laminar) and visc.nu4 > 0 else math.inf
    return Model(
        scene=scene,
        dim=dim,
        dp=dp,
        h=h,
        c0=c0,
        hswl=hswl,
        eos=eos,
        kernel=kernel,
        visc=visc,
        ddt=ddt,
        tensile=tensile,
        grid=grid,
        limits=limits,
        dt_min=scene.time.dt_min_coef * min(h / c0, dt_visc),
        dt_visc=dt_visc,
        mass=scene.rho0 * dp**dim,
        mdbc=uses_mdbc(scene),
        moving=bool(scene.motion),
        shifting=make_shifting(scene.shifting, h, dp, dim),
    )


def column_top(pos, fluid, dp, dim, reach=0):
    """Per particle, the top of the fluid column over it [m]: the highest fluid particle in the
    columns (dp wide) within `reach` columns, plus dp/2 (NaN where there is none)."""
    up = dim - 1
    keys = np.floor(pos[:, :up] / dp).astype(np.int64)
    idx = keys - keys.min(0) + reach
    tops = np.full(tuple(idx.max(0) + 1 + reach), -np.inf)
    np.maximum.at(tops, tuple(idx[fluid].T), pos[fluid, up])
    if reach:  # the largest over the (2 reach + 1)^(dim-1) neighbouring columns
        near = tops.copy()
        padded = np.pad(tops, reach, constant_values=-np.inf)
        for off in np.ndindex(*(2 * reach + 1,) * up):
            near = np.maximum(near, padded[tuple(slice(o, o + n) for o, n in zip(off, tops.shape))])
        tops = near
    top = tops[tuple(idx.T)] + SURFACE_OFFSET * dp
    top[~np.isfinite(top)] = np.nan
    return top


def initial_density(model: Model, pos, kind, mode="hydrostatic"):
    """Initial density [kg/m^3]: rho0, or hydrostatic below the top of each fluid column
    (columns dp wide). A boundary particle takes the highest fluid column within 2h of it
    horizontally, so side walls start in balance with the fluid beside them."""
    rho = np.full(len(kind), model.eos.rho0)
    g = float(np.linalg.norm(model.scene.gravity))
    if mode == "uniform" or g == 0.0:
        return rho
    dim, dp = model.dim, model.dp
    fluid = kind == FLUID
    top = column_top(pos, fluid, dp, dim)
    reach = int(math.ceil(2.0 * model.h / dp))
    top[~fluid] = column_top(np.concatenate([pos[fluid], pos[~fluid]]), np.arange(len(pos)) < fluid.sum(), dp, dim, reach)[fluid.sum() :]
    depth = top - pos[:, dim - 1]
    wet = np.isfinite(depth) & (depth > 0)
    rho[wet] = hydrostatic_density(model.eos, g, depth[wet])
    return rho


def fresh_state(scene: Scene):
    """The state of a new run: the scene's particles, at rest unless a shape or the scene's
    initial flow gives them a velocity, with the scene's initial density (hydrostatic by
    default) plus the background pressure and the flow's. With open boundaries, each zone's buffer particles and
    slots follow the scene's particles (openbc/pool.py), with aux arrays `zone` and `serial`."""
    parts = build_particles(scene)
    pos, vel, kind, mk, pool = parts.pos, parts.vel, parts.kind, parts.mk, None
    if scene.zones:
        pool = add_zones(scene, pos, vel, kind, mk)
        pos, vel, kind, mk = pool.pos, pool.vel, pool.kind, pool.mk
    placed = kind if pool is None else np.where(holds_particle(pool.status), kind, -1)  # free slots hold no fluid
    model = make_model(scene, pos[placed != -1], kind[placed != -1])
    rho = initial_density(model, pos, placed, scene.initial.density)
    flow = scene.initial.flow
    if flow is not None:  # its velocity, and its pressure on top of the initial density's
        fluid = kind == FLUID
        v, p = FLOWS[flow["type"]](pos[fluid], float(flow["speed"]), float(flow["length"]), scene.rho0)
        vel[fluid] = v
        rho[fluid] = density(model.eos, pressure(model.eos, rho[fluid], np.empty(len(p))) + p)
    if scene.initial.pressure:  # walls too: they start in balance with the fluid beside them
        rho = density(model.eos, pressure(model.eos, rho, np.empty(len(rho))) + scene.initial.pressure)
    st = State.from_particles(pos, vel, rho, model.mass, kind, mk)
    if pool is not None:
        st.status = pool.status
        st.aux["zone"] = pool.zone
        st.aux["serial"] = st.idp.copy()
    return st
