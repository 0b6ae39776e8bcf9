"""The pair terms on 2-4 hand-placed particles against hand computations of the formulas in
docs/physics.md (DualSPHysics 5.4's definitions): pressure, artificial and laminar viscosity,
continuity, each density diffusion model, the tensile correction, the CFL time step, mDBC walls
(dry walls, Molteni next to ghost-interpolated walls) and the no-penetration correction."""

import math

import numpy as np
import pytest

from sphcore.config.scene import load_scene
from sphcore.core.codes import FIXED, FLUID
from sphcore.core.integrators import variable_dt
from sphcore.core.kernels import evaluate, make_kernel
from sphcore.core.neighbours import make_grid, sort_by_cell
from sphcore.physics.density_diffusion import make_ddt
from sphcore.physics.eos import make_tait, pressure
from sphcore.physics.forces import Rates, Terms, count_fluid, interact
from sphcore.physics.tensile import Tensile
from sphcore.physics.viscosity import make_viscosity
from sphcore.prepare.model import make_model
from sphcore.prepare.particles import build_particles
from sphcore.walls.model import Walls

from ..conftest import SCENES

DP = 0.1
H = 1.2 * DP
C0 = 20.0
EOS = make_tait(1000.0, C0, 7.0)
G = np.array([0.0, -9.81, 0.0])
ETA2 = 0.01 * H * H


class Pairs:
    """Particles at given positions in a 2D box, sorted once (the order is kept: each lies in
    its own place in the sort, so index k stays particle k when the positions are distinct)."""

    def __init__(self, pos, vel, rho, kind, kernel="wendland"):
        n = len(pos)
        self.pos = np.zeros((n, 3))
        self.pos[:, :2] = pos
        self.vel = np.zeros((n, 3))
        self.vel[:, :2] = vel
        self.rho = np.array(rho, float)
        self.kind = np.array(kind, np.int32)
        self.mass = np.full(n, 1000.0 * DP**2)
        self.kernel = make_kernel(kernel, H, 2)
        grid = make_grid([-1.0, -1.0, 0.0], [1.0, 1.0, 0.0], 2 * H)
        order, self.cells = sort_by_cell(self.pos, np.ones(n, bool), grid)
        for k in ("pos", "vel", "rho", "kind", "mass"):
            setattr(self, k, getattr(self, k)[order])
        self.order = order
        self.p = pressure(EOS, self.rho, np.empty(n))
        self.nfluid = np.zeros(n + 1, np.int64)
        count_fluid(self.kind, self.nfluid)

    def index(self, k):
        """Sorted index of the k-th particle given."""
        return int(np.flatnonzero(self.order == k)[0])

    def run(self, visc=None, ddt=None, tensile=None, walls=None, nopen=False):
        """(ace, drho, vdt, npen) of the pair loop with these terms (npen only with nopen)."""
        n = len(self.rho)
        rates = Rates(np.zeros((n, 3)), np.zeros(n), np.zeros(n), np.full((n, 3), np.nan) if nopen else None, None)
        interact(self, self.cells, self.nfluid, Terms(self.kernel, visc, ddt, tensile, walls, None), rates)
        return rates.ace, rates.drho, rates.vdt, rates.npen

    def pair(self, a, b):
        """r_ab, |r|, v_ab, W, F of the given particles a and b."""
        ia, ib = self.index(a), self.index(b)
        r = self.pos[ia] - self.pos[ib]
        d = float(np.linalg.norm(r))
        w, f = evaluate(self.kernel, np.array([d]))
        return ia, ib, r, d, self.vel[ia] - self.vel[ib], float(w[0]), float(f[0])


def two_fluid(vel_b=(-0.3, 0.1), rho=(1002.0, 1000.5)):
    return Pairs([(0.0, 0.0), (0.9 * DP, 0.4 * DP)], [(0.2, 0.0), vel_b], rho, [FLUID, FLUID])


def test_pressure_and_continuity_of_two_particles():
    s = two_fluid()
    ace, drho, vdt, _ = s.run()
    ia, ib, r, d, v, w, f = s.pair(0, 1)
    m, ra, rb = s.mass[ib], s.rho[ia], s.rho[ib]
    want = -m * (s.p[ia] + s.p[ib]) / (ra * rb) * f * r
    np.testing.assert_allclose(ace[ia], want, rtol=1e-13)
    np.testing.assert_allclose(ace[ib], -want * s.mass[ia] / m, rtol=1e-13)  # antisymmetric
    assert math.isclose(drho[ia], ra * m / rb * (v @ r) * f, rel_tol=1e-13)
    assert math.isclose(vdt[ia], abs(v @ r) / (d * d + ETA2), rel_tol=1e-13)


def test_artificial_and_laminar_viscosity():
    s = two_fluid()  # approaching pair: v_ab . r_ab < 0
    ia, ib, r, d, v, w, f = s.pair(0, 1)
    assert v @ r < 0
    ra, rb, m = s.rho[ia], s.rho[ib], s.mass[ib]
    base = s.run()[0][ia]
    alpha = 0.05
    art = s.run(visc=make_viscosity({"model": "artificial", "alpha": alpha}, C0, H))[0][ia] - base
    mu = H * (v @ r) / (d * d + ETA2)
    pi_ab = -alpha * C0 * mu / (0.5 * (ra + rb))
    np.testing.assert_allclose(art, -m * pi_ab * f * r, rtol=1e-12)
    nu = 1e-3
    lam = s.run(visc=make_viscosity({"model": "laminar", "nu": nu}, C0, H))[0][ia] - base
    np.testing.assert_allclose(lam, m * 4 * nu * (r @ (f * r)) / ((ra + rb) * (d * d + ETA2)) * v, rtol=1e-12)
    # separating pairs feel no artificial viscosity
    sep = two_fluid(vel_b=(0.5, 0.3))
    assert sep.pair(0, 1)[4] @ sep.pair(0, 1)[2] > 0
    np.testing.assert_array_equal(sep.run(visc=make_viscosity({"model": "artificial", "alpha": alpha}, C0, H))[0], sep.run()[0])


def test_density_diffusion_models():
    s = two_fluid()
    ia, ib, r, d, v, w, f = s.pair(0, 1)
    ra, rb, V = s.rho[ia], s.rho[ib], s.mass[ib] / s.rho[ib]
    cont = s.run()[1][ia]
    c = 0.1 * 2 * H * C0
    mol = s.run(ddt=make_ddt({"model": "molteni", "delta": 0.1}, H, C0, EOS, G))[1][ia] - cont
    assert math.isclose(mol, c * (ra - rb) * f * d * d / (d * d + ETA2) * V, rel_tol=1e-11)
    rho_h = 1000.0 * ((1 + 1000.0 * 9.81 * r[1] / EOS.B) ** (1 / 7) - 1)
    fou = s.run(ddt=make_ddt({"model": "fourtakas", "delta": 0.1}, H, C0, EOS, G))[1][ia] - cont
    assert math.isclose(fou, -c * ((rb - ra) - rho_h) * f * d * d / (d * d + ETA2) * V, rel_tol=1e-9)


def test_fourtakas_vanishes_on_an_exact_hydrostatic_state():
    # a at the free surface (p = 0), b below it at the Tait density of p = rho0 g depth: the pair's
    # density difference is exactly rho^H_ab, so a's Fourtakas term is zero (hydrostatic_rho to < 2e-11)
    depth = 0.5 * DP
    rho_b = 1000.0 * (1 + 1000.0 * 9.81 * depth / EOS.B) ** (1 / 7)
    s = Pairs([(0.0, 0.0), (0.3 * DP, -depth)], [(0, 0), (0, 0)], [1000.0, rho_b], [FLUID, FLUID])
    ia = s.index(0)
    for model in ("fourtakas", "fourtakas_full"):
        d = s.run(ddt=make_ddt({"model": model, "delta": 0.1}, H, C0, EOS, G))[1][ia]
        mol = s.run(ddt=make_ddt({"model": "molteni", "delta": 0.1}, H, C0, EOS, G))[1][ia]
        assert abs(d) < 1e-8 * abs(mol), (model, d, mol)


@pytest.mark.parametrize("p_a", [1000.0 * 9.81 * 0.9, 2000.0])  # a at 0.9 m depth; a background pressure of 2 kPa
def test_fourtakas_leaves_a_residual_where_the_pressure_is_not_zero(p_a):
    # rho^H_ab is the hydrostatic density difference about p = 0. With a at pressure p_a and b
    # rho0 g z below it on the exact Tait state, rho_b - rho_a = rho0 [(1 + (p_a + rho0 g z)/B)^(1/7)
    # - (1 + p_a/B)^(1/7)], about rho^H_ab (1 + p_a/B)^(1/7 - 1): the term is not zero but
    # 1 - (1 + p_a/B)^(6/7), about -(6/7) p_a/B, of the whole hydrostatic part (here B = 5.7e4 Pa:
    # -13% at 0.9 m, -3% at 2 kPa; at c0 = 20 sqrt(g H) and H's depth, -1.5%)
    z = 0.5 * DP
    rho = lambda p: 1000.0 * (1 + p / EOS.B) ** (1 / 7)  # noqa: E731
    ra, rb = rho(p_a), rho(p_a + 1000.0 * 9.81 * z)
    s = Pairs([(0.0, 0.0), (0.3 * DP, -z)], [(0, 0), (0, 0)], [ra, rb], [FLUID, FLUID])
    ia, ib, r, d, v, w, f = s.pair(0, 1)
    V, c = s.mass[ib] / rb, 0.1 * 2 * H * C0
    cont = s.run()[1][ia]
    fou = s.run(ddt=make_ddt({"model": "fourtakas", "delta": 0.1}, H, C0, EOS, G))[1][ia] - cont
    rho_h = 1000.0 * ((1 + 1000.0 * 9.81 * z / EOS.B) ** (1 / 7) - 1)
    assert math.isclose(fou, -c * ((rb - ra) - rho_h) * f * d * d / (d * d + ETA2) * V, rel_tol=1e-6)
    hydro = -c * (rb - ra) * f * d * d / (d * d + ETA2) * V  # the whole hydrostatic part
    assert fou / hydro == pytest.approx(1 - (1 + p_a / EOS.B) ** (6 / 7), rel=0.01)
    assert fou / hydro == pytest.approx(-6 / 7 * p_a / EOS.B, rel=0.05)


def test_tensile_correction_uses_w_at_h_over_1p5():
    s = Pairs([(0.0, 0.0), (0.8 * DP, 0.2 * DP)], [(0, 0), (0, 0)], [998.0, 997.0], [FLUID, FLUID], kernel="cubic")
    ia, ib, r, d, v, w, f = s.pair(0, 1)
    w_ref = float(evaluate(s.kernel, np.array([H / 1.5]))[0][0])
    tens = s.run(tensile=Tensile(1.0 / w_ref))[0][ia] - s.run()[0][ia]
    R = [-0.2 * s.p[k] / s.rho[k] ** 2 if s.p[k] < 0 else 0.01 * s.p[k] / s.rho[k] ** 2 for k in (ia, ib)]
    np.testing.assert_allclose(tens, -s.mass[ib] * sum(R) * (w / w_ref) ** 4 * f * r, rtol=1e-12)


def test_model_tensile_reference_spacing():
    # the default coefh gives h = 1.22 dp in 2D: the reference spacing h / 1.5 = 0.82 dp, not dp
    sc = load_scene(SCENES / "dambreak_2d.yaml", ["sph.kernel=cubic", "sph.tensile_correction=true", "sph.coefh=0.866025"], dp=0.05)
    parts = build_particles(sc)
    m = make_model(sc, parts.pos, parts.kind)
    w_ref = float(evaluate(m.kernel, np.array([m.h / 1.5]))[0][0])
    assert abs(m.h / 1.5 - m.dp) > 0.1 * m.dp  # the scene's h is not 1.5 dp: W(dp) would differ
    assert math.isclose(m.tensile.inv_wdp * w_ref, 1.0, rel_tol=1e-14)


def test_cfl_time_step_of_two_particles():
    # dt = cfl min(sqrt(h / |a|), h / (max(c0, 10 vmax) + h |v.r| / (r^2 + eta^2)))
    s = two_fluid(vel_b=(-40.0, 0.0))  # a violent approach: the viscous part of dt_cv matters
    ace, drho, vdt, _ = s.run()
    ia, ib, r, d, v, w, f = s.pair(0, 1)
    amax = np.linalg.norm(ace[:2], axis=1).max()
    vmax = np.linalg.norm(s.vel[:2], axis=1).max()
    dt_cv = H / (max(C0, 10 * vmax) + H * abs(v @ r) / (d * d + ETA2))
    want = 0.2 * min(math.sqrt(H / amax), dt_cv)
    got = variable_dt(2, s.kind, ace, s.vel, vdt, H, C0, 0.2, math.inf)
    print(
        f"two-particle dt {got:.6e} s (hand {want:.6e}); the viscous part is "
        f"{H * abs(v @ r) / (d * d + ETA2) / max(C0, 10 * vmax):.2f} of the sound part"
    )
    assert math.isclose(got, want, rel_tol=1e-12)


def fluid_by_a_wall(off=False, ghost=True, wall_y=-0.5 * DP, ndist=0.5 * DP):
    """Fluid a at (0, 0), fluid b beside it, and a first-layer wall particle w below a with a
    normal +y at distance dp/2 from the interface."""
    s = Pairs(
        [(0.0, 0.0), (0.9 * DP, 0.3 * DP), (0.1 * DP, wall_y)],
        [(0.0, -0.4), (0.0, 0.0), (0.0, 0.0)],
        [1001.0, 1000.2, 1003.0],
        [FLUID, FLUID, FIXED],
    )
    n = 3
    iw = s.index(2)
    walls = Walls(
        np.zeros((n, 3)),
        np.arange(n) == iw if off else np.zeros(n, bool),
        np.arange(n) == iw if ghost else np.zeros(n, bool),
        np.arange(n) == iw,
        np.zeros((n, 3)),
        np.zeros(n),
        DP,
    )
    walls.normal[iw, 1] = 1.0
    walls.ndist[iw] = ndist
    return s, walls


def test_molteni_sums_mdbc_walls_and_cancels_next_to_dbc():
    s, walls = fluid_by_a_wall()
    ddt = make_ddt({"model": "molteni", "delta": 0.1}, H, C0, EOS, G)
    ia = s.index(0)
    c = 0.1 * 2 * H * C0
    want = 0.0
    for b in (1, 2):
        _, ib, r, d, v, w, f = s.pair(0, b)
        want += c * (s.rho[ia] - s.rho[ib]) * f * d * d / (d * d + ETA2) * s.mass[ib] / s.rho[ib]
    cont = s.run(walls=walls)[1][ia]
    assert math.isclose(s.run(ddt=ddt, walls=walls)[1][ia] - cont, want, rel_tol=1e-11)
    # next to a DBC wall (no mDBC, or an mDBC mk without ghost) the whole term is cancelled
    assert s.run(ddt=ddt)[1][ia] == s.run()[1][ia]
    walls.ghost[:] = False
    assert s.run(ddt=ddt, walls=walls)[1][ia] == cont


def test_dry_wall_exerts_nothing_but_cancels_ddt_and_stops_penetration():
    wet, _ = fluid_by_a_wall()
    dry, walls_dry = fluid_by_a_wall(off=True)
    ia = wet.index(0)
    fluid_only = Pairs(
        wet.pos[[wet.index(0), wet.index(1)], :2], wet.vel[[wet.index(0), wet.index(1)], :2], [1001.0, 1000.2], [FLUID, FLUID]
    )
    ace_f, drho_f, _, _ = fluid_only.run()
    ace, drho, _, npen = dry.run(walls=walls_dry, nopen=True)
    np.testing.assert_allclose(ace[ia], ace_f[fluid_only.index(0)], rtol=1e-14)  # no force, no continuity
    assert math.isclose(drho[ia], drho_f[fluid_only.index(0)], rel_tol=1e-14)
    fou = make_ddt({"model": "fourtakas", "delta": 0.1}, H, C0, EOS, G)
    assert dry.run(ddt=fou, walls=walls_dry)[1][ia] == drho[ia]  # the dry wall still cancels DDT
    assert fluid_only.run(ddt=fou)[1][fluid_only.index(0)] != drho_f[fluid_only.index(0)]
    # fluid a (0.5 dp above the wall particle, at the interface) moving down at 0.4 m/s
    assert math.isclose(npen[ia, 1], -(3 - 4 * 0.5) * -0.4, rel_tol=1e-12)
    assert np.isnan(npen[ia, 0])


@pytest.mark.parametrize("rn, factor", [(0.6, 0.6), (0.5, 1.0), (0.25, 2.0), (0.1, 2.0), (-0.3, 2.0), (-0.8, 2.0)])
def test_no_penetration_grows_with_depth(rn, factor):
    # the wall particle sits rn dp below fluid a: rn < 0 means a is already behind it
    s, walls = fluid_by_a_wall(wall_y=-rn * DP)
    ia = s.index(0)
    npen = s.run(walls=walls, nopen=True)[3]
    assert math.isclose(npen[ia, 1], factor * 0.4, rel_tol=1e-12), (rn, npen[ia])


def test_no_penetration_never_pulls_towards_a_corner_particle():
    # a corner wall particle (d = dp / sqrt 2: its gate reaches r.n < 0.75 * 2d = 1.06 dp) with
    # fluid at r.n = 0.9 dp: the factor 3 - 4 * 0.9 would be negative; no correction instead
    s, walls = fluid_by_a_wall(wall_y=-0.9 * DP, ndist=DP / np.sqrt(2))
    assert np.isnan(s.run(walls=walls, nopen=True)[3][s.index(0)]).all()
