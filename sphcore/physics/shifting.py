"""Particle shifting (docs/physics.md §13): fluid particles are moved a little off their
streamlines, down the gradient of the particle concentration C, so that they neither cluster
along streamlines nor open voids where the pressure drops.

Both models use the concentration gradient and the divergence of the position,
    grad C_a = sum_b V_b grad_a W_ab,      div r_a = -sum_b V_b r_ab . grad_a W_ab  (~ dim inside),
over the fluid neighbours and, with `neighbours: fluid_and_walls`, the wall ones (V_b = m_b/rho_b;
a dry mDBC wall has m_b = 0). `particles` keeps particles with a wall neighbour (any, or fixed
only) from being shifted, DualSPHysics' modes nobound and nofixed. Every shift component is
clamped to 0.1 dp.

fickian (Lind et al. 2012; DualSPHysics `Shifting`, coefficient A = -2):
    dr_a = A h |v_a| dt grad C_a,
    scaled by (div r_a - TFS) / (dim - TFS) where div r_a >= TFS and zero below (the free-surface
    threshold TFS, 1.5 in 2D and 2.75 in 3D unless given; 0 turns it off). grad C and div r are
    summed in the pair loop (forces.py, the `Fickian` term) at the positions of the corrector
    (of the step for Verlet); the shift is added to that position update.
correction (either model, not with ALE), by one more neighbour pass (shift_corrections.py); DualSPHysics
    corrects neither: taylor (Lind et al. 2012) corrects what a shifted particle carries to its new
    place, phi_a' = phi_a + dr_a . grad phi_a for v and rho; volume adds the ALE continuity term
    below alone (dr . grad rho in the continuum, plus a term where a wall cuts the kernel).
hold_volume (either model, not with open boundaries): the fluid volume sum m/rho is held by one
    uniform density rate (shift_corrections.hold_volume); in a closed domain the shift otherwise
    lets the mean density drift.
advanced (DualSPHysics 5.4 `ShiftingAdv`, after Sun et al. 2017 and 2019, coefficient A = -0.01; its
    two neighbour passes are in shifting_advanced.py):
    before the step (positions at n) every fluid particle is classified: div r < T_splash
    (1.1 in 2D, 1.8 in 3D) splash; div r < TFS (0: no surface treatment, all inside) (1.7 in 2D, 2.75 in 3D) free-surface candidate,
    with the normal n_a = -L_a^-1 grad C_a / |.| (L_a = -sum_b V_b r_ab (x) grad_a W_ab, the
    first-order correction), kept on the surface unless a neighbour lies in its umbrella region
    (Marrone et al. 2010); then
        dr_a = A h min(h, d_a) g_a,
    with d_a the distance to the nearest surface neighbour (2h when none is in reach) and
    g_a = grad C_a inside, g_a = grad C_a - theta n (n . grad C_a) near or on the surface
    (n the own normal on the surface, the Shepard average of the surface neighbours' normals
    below it; theta = clamp((2h - d_a)/h, 0, 1)): tangential only near the surface. No shift for
    splash particles, for surface particles that touch a wall or sit on a sharp corner (normals
    more than 0.52 rad apart), and for near-surface particles that touch a wall.
    The shift computed at n is added in the corrector (in the step for Verlet).
    With `ale: true` (either model) the shifting velocity du = dr/dt enters the equations as the ALE
    corrections of Sun et al. (2019), d/dt = D/Dt + du . grad:
        drho_a/dt += sum_b V_b F_ab [rho_b du_b + rho_a du_a + rho_a (du_a - du_b)] . r_ab
        dv_a/dt   += sum_b V_b F_ab [v_b (du_b . r_ab) + v_a (du_a . r_ab) + v_a ((du_a - du_b) . r_ab)]
    the conservative form of div(rho du) and div(v du) and the consistent one of div du. The pair
    loop sums them per unit 1/dt (the `Ale` term) and `add_ale` scales them once dt is known.
    The Fickian model's shift is known only after the corrector's pair loop, so with `ale: true`
    its ALE terms are summed by shift_corrections.correct_shift after it.
"""

import math
from collections import namedtuple

from numba import prange

from sphcore.core.codes import FIXED, FLUID
from sphcore.core.jit import by_term, pjit, shared
from sphcore.physics.shift_corrections import CORRECTION, ale_pair

MODELS = ("none", "fickian", "advanced")
COEFFICIENT = {"fickian": -2.0, "advanced": -0.01}  # DualSPHysics' ShiftCoef and ShiftAdvCoef
# the divergence-of-position thresholds by dimension: fickian's TFS, advanced's surface and splash
THRESHOLD = {"fickian": {2: 1.5, 3: 2.75}, "advanced": {2: 1.7, 3: 2.75}}
SPLASH = {2: 1.1, 3: 1.8}
STOP = {"all": 0, "away_from_walls": 1, "away_from_fixed_walls": 2}  # which particles are shifted
MAX_SHIFT = 0.1  # the largest shift per component, in dp

# walls: wall neighbours count in the sums; stop: STOP code; ah = A h [m]; tfs: the threshold
# (0: off); dim; max_shift [m]; correction: shift_corrections.CORRECTION code; hold_volume: the
# fluid volume is held (shift_corrections.hold_volume); ale: the ALE terms are on (fickian: in
# shift_corrections.correct_shift)
COMMON = ["walls", "stop", "ah", "tfs", "dim", "max_shift", "correction", "hold_volume"]
Fickian = namedtuple("Fickian", [*COMMON, "ale"])
# as Fickian, plus h [m], the splash threshold and whether the ALE terms are on
Advanced = namedtuple("Advanced", [*COMMON, "h", "splash", "ale"])
# the pair loop's ALE term: dr (N, 3) [m], the shift of this step in the sorted order
Ale = namedtuple("Ale", ["dr"])


def make_shifting(spec: dict, h: float, dp: float, dim: int):
    """The shifting term from the scene's `physics.shifting` block, or None when off."""
    model = spec["model"]
    if model == "none":
        return None
    coef = COEFFICIENT[model] if spec["coefficient"] is None else float(spec["coefficient"])
    tfs = THRESHOLD[model][dim] if spec["free_surface_threshold"] is None else float(spec["free_surface_threshold"])
    walls = spec["neighbours"] == "fluid_and_walls"
    common = (walls, STOP[spec["particles"]], coef * h, tfs, dim, MAX_SHIFT * dp, CORRECTION[spec["correction"]], bool(spec["hold_volume"]))
    if model == "fickian":
        return Fickian(*common, bool(spec["ale"]))
    return Advanced(*common, h, SPLASH[dim], bool(spec["ale"]))


def pair_term(shifting, state):
    """What the pair loop computes for shifting: the Fickian sums, the ALE terms, or nothing."""
    if isinstance(shifting, Fickian):
        return shifting
    if isinstance(shifting, Advanced) and shifting.ale:
        return Ale(state.aux["shift"])
    return None


@shared(inline=True)
def stops(shift, kind_j):
    """True when a wall neighbour of kind kind_j keeps the particle from being shifted."""
    return shift.stop == 1 or (shift.stop == 2 and kind_j == FIXED)


def _no_own_shift(shift, i):
    return 0.0, 0.0, 0.0


def _own_ale_shift(shift, i):
    return shift.dr[i, 0], shift.dr[i, 1], shift.dr[i, 2]


@by_term({Fickian: _no_own_shift, Ale: _own_ale_shift})
def own_shift(shift, i):
    """(du, dv, dw): particle i's shift of the step for the ALE terms, zeros for the Fickian sums."""


def _fickian_pair(shift, j, fluid_j, kind_j, vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j):
    stop = not fluid_j and stops(shift, kind_j)
    if fluid_j or shift.walls:
        return vF * dx, vF * dy, vF * dz, -vF * r2, stop
    return 0.0, 0.0, 0.0, 0.0, stop


def _ale_pair(shift, j, fluid_j, kind_j, vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j):
    ar = vF * (dui * dx + dvi * dy + dwi * dz)  # V_j F (du_i . r_ij)
    br = 0.0  # a wall is not shifted (du_j = 0), but its share of i's kernel counts (DualSPHysics)
    if fluid_j:
        br = vF * (shift.dr[j, 0] * dx + shift.dr[j, 1] * dy + shift.dr[j, 2] * dz)
    a0, a1, a2, a3 = ale_pair(ar, br, ui, vi, wi, rho_i, uj, vj, wj, rho_j)
    return a0, a1, a2, a3, False


@by_term({Fickian: _fickian_pair, Ale: _ale_pair})
def shift_pair(shift, j, fluid_j, kind_j, vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j):
    """One neighbour's part of the shifting sums as (s0, s1, s2, s3, stop), with vF = V_j F_ij.
    Fickian: grad C (s0..s2) and div r (s3), stop when the neighbour is a wall that keeps the
    particle from being shifted. Ale: the ALE terms of ace (s0..s2) and drho (s3) per unit 1/dt,
    from the shifts (dui, dvi, dwi) of i and j's in shift.dr (zero for a wall neighbour, whose
    part of the kernel still counts)."""


NO_SHIFT_SUMS = (0.0, 0.0, 0.0, 0.0, False)  # what a particle's gather starts its sums from


@shared(inline=True)
def add_shift_pair(sums, shift, j, fluid_j, kind_j, vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j):
    """The running sums (s0, s1, s2, s3, stop) with shift_pair's part of neighbour j added."""
    c0, c1, c2, c3, stop = shift_pair(shift, j, fluid_j, kind_j, vF, dx, dy, dz, r2, dui, dvi, dwi, ui, vi, wi, rho_i, uj, vj, wj, rho_j)
    return sums[0] + c0, sums[1] + c1, sums[2] + c2, sums[3] + c3, sums[4] or stop


@shared
def store_shift_sums(i, out, sums):
    """What a particle's gather summed with add_shift_pair, into out[i] (NaN in out[i, 3]: a wall
    stops its shift)."""
    out[i, 0] = sums[0]
    out[i, 1] = sums[1]
    out[i, 2] = sums[2]
    out[i, 3] = math.nan if sums[4] else sums[3]


@shared(inline=True)
def clamp_shift(v, most):
    return min(max(v, -most), most)


@shared(inline=True)
def fickian_particle(term, scale, i, kind, vel, sums, dr):
    """dr[i] [m]: particle i's Fickian shift at scale = A h dt [m s], from the pair loop's sums
    (N, 4): grad C [1/m] and div r (NaN: not shifted)."""
    dr[i, 0] = 0.0
    dr[i, 1] = 0.0
    dr[i, 2] = 0.0
    divr = sums[i, 3]
    if kind[i] != FLUID or math.isnan(divr):
        return
    u = scale * math.sqrt(vel[i, 0] ** 2 + vel[i, 1] ** 2 + vel[i, 2] ** 2)
    if term.tfs > 0.0:
        u = 0.0 if divr < term.tfs else u * (divr - term.tfs) / (term.dim - term.tfs)
    for d in range(term.dim):
        dr[i, d] = clamp_shift(u * sums[i, d], term.max_shift)


@pjit
def fickian_shift(term, dt, n, kind, vel, sums, dr):
    """dr (N, 3) [m]: the Fickian shift of the first n particles over dt [s], from the pair loop's
    sums (N, 4): grad C [1/m] and div r (NaN: not shifted)."""
    scale = term.ah * dt
    for i in prange(n):
        fickian_particle(term, scale, i, kind, vel, sums, dr)


@shared(inline=True)
def add_ale_particle(i, kind, ace, drho, sums, inv_dt):
    """Add to fluid particle i's rates the ALE terms the pair loop summed for it per unit 1/dt
    (sums (N, 4): ace, drho), at 1/dt [1/s]."""
    if kind[i] == FLUID:
        for d in range(3):
            ace[i, d] += inv_dt * sums[i, d]
        drho[i] += inv_dt * sums[i, 3]


@pjit
def add_ale(n, kind, ace, drho, sums, inv_dt):
    """add_ale_particle over the first n particles (the GPU's launch: gpu/shifting.py)."""
    for i in prange(n):
        add_ale_particle(i, kind, ace, drho, sums, inv_dt)
