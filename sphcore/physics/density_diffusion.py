"""Density diffusion terms (DDT) added to the continuity equation (docs/physics.md §5).

Molteni & Colagrossi (2009):
    D_a = delta 2h c0 sum_b (rho_a - rho_b) F_ab r^2/(r^2 + eta^2) V_b
Fourtakas et al. (2019), the hydrostatic part removed:
    D_a = -delta 2h c0 sum_b [(rho_b - rho_a) - rho^H_ab] F_ab r^2/(r^2 + eta^2) V_b
    rho^H_ab = rho0 [(1 - rho0 (g . r_ab)/B)^(1/gamma) - 1]   (g . r_ab = -|g| z_ab)
Boundary neighbours (DualSPHysics 5.4, `JSphCpu::InteractionForcesFluid`): `fourtakas` cancels the
whole term of a fluid particle that has any boundary neighbour within 2h, dry or not;
`fourtakas_full` skips boundary neighbours and keeps the fluid sum; `molteni` cancels it next to a
DBC wall but sums mDBC walls like fluid, with their ghost-interpolated density.
"""

from collections import namedtuple

from sphcore.core.jit import shared

# The three models as one term, so that they share one compiled pair loop: Molteni's is
# Fourtakas' with rho^H = 0, and the flags are tested at run time (`hydrostatic` once per fluid
# pair, the same way for every pair of a run; the others at boundary neighbours only).
# c = delta 2h c0 [m^2/s]; hydrostatic: rho^H enters (fourtakas, fourtakas_full); kgx, kgy, kgz
# = -(rho0/B) g [1/m], so that x = kg . r_ab; rho0 [kg/m^3]; inv_gamma; b1 .. b5 = rho0
# C(1/gamma, n) [kg/m^3], the binomial series of rho0 [(1 + x)^(1/gamma) - 1]
# (hydrostatic_rho); cancels: a boundary neighbour switches the particle's whole DDT off
# (molteni, fourtakas); sums_walls: mDBC wall neighbours enter the sum like fluid ones, with
# their ghost-interpolated density (molteni)
DensityDiffusion = namedtuple(
    "DensityDiffusion",
    ["c", "hydrostatic", "kgx", "kgy", "kgz", "rho0", "inv_gamma", "b1", "b2", "b3", "b4", "b5", "cancels", "sums_walls"],
)

MODELS = ("none", "molteni", "fourtakas", "fourtakas_full")


def make_ddt(spec: dict, h: float, c0: float, eos, gravity):
    """DDT term from the scene's `physics.density_diffusion` block, or None when switched off or
    when delta is zero (a term that vanishes costs nothing)."""
    model = spec["model"]
    if model == "none" or float(spec["delta"]) == 0.0:
        return None
    if model not in MODELS:
        raise ValueError(f"unknown density diffusion model {model!r}")
    c = float(spec["delta"]) * 2.0 * h * c0
    g = [float(v) for v in gravity] + [0.0] * (3 - len(gravity))
    k = eos.rho0 / eos.B
    a = 1.0 / eos.gamma
    b1, b2, b3, b4, b5 = (eos.rho0 * b for b in binomial_series(a))
    return DensityDiffusion(
        c=c, hydrostatic=model != "molteni", kgx=-k * g[0], kgy=-k * g[1], kgz=-k * g[2], rho0=eos.rho0, inv_gamma=a,
        b1=b1, b2=b2, b3=b3, b4=b4, b5=b5, cancels=model != "fourtakas_full", sums_walls=model == "molteni",
    )  # fmt: skip


def ddt_name(ddt) -> str:
    """The model of a DDT term as the outputs name it: MolteniColagrossi, Fourtakas or
    FourtakasFull."""
    return "MolteniColagrossi" if ddt.sums_walls else "Fourtakas" if ddt.cancels else "FourtakasFull"


def binomial_series(a, terms=5):
    """The coefficients C(a, n), n = 1 .. terms, of (1 + x)^a - 1 = sum_n C(a, n) x^n."""
    out, c = [], 1.0
    for n in range(1, terms + 1):
        c *= (a - n + 1) / n
        out.append(c)
    return out


@shared(inline=True)
def hydrostatic_rho(ddt, x):
    """rho0 [(1 + x)^(1/gamma) - 1] [kg/m^3] of a Fourtakas term. Here |x| = rho0 |g| |z_ab| / B
    is ~1e-3 (B ~ 100 rho0 g hswl), where the five terms of the binomial series in ddt.b1 ..
    b5 give it to < 2e-11 relative (|x| <= 1e-2; four terms would leave 1.5e-9 at 1/gamma =
    1/7) at a fraction of the cost of pow."""
    return hydrostatic_rho_pair(ddt, x)[0]


@shared(inline=True)
def hydrostatic_rho_pair(ddt, x):
    """(hydrostatic_rho(x), hydrostatic_rho(-x)) [kg/m^3]: rho^H_ab and rho^H_ba of a pair, from
    the series' odd and even parts (E + O and E - O), each summed by Horner's rule in x^2."""
    if abs(x) > 1e-2:
        return ddt.rho0 * ((1.0 + x) ** ddt.inv_gamma - 1.0), ddt.rho0 * ((1.0 - x) ** ddt.inv_gamma - 1.0)
    x2 = x * x
    odd = x * (ddt.b1 + x2 * (ddt.b3 + x2 * ddt.b5))
    even = x2 * (ddt.b2 + x2 * ddt.b4)
    return even + odd, even - odd


@shared(inline=True)
def hydrostatic_part(ddt, dx, dy, dz):
    """(rho^H_ab, rho^H_ba) [kg/m^3] of a pair r_ab = (dx, dy, dz) [m]; zero without the
    hydrostatic part (Molteni: the series evaluated at x = 0 made its pair loop 6% slower)."""
    if not ddt.hydrostatic:
        return 0.0, 0.0
    return hydrostatic_rho_pair(ddt, ddt.kgx * dx + ddt.kgy * dy + ddt.kgz * dz)


@shared(inline=True)
def ddt_pairs(ddt, dx, dy, dz, r2, ir, F, rho_a, rho_b, V_a, V_b):
    """A fluid pair's two contributions [kg/m^3/s], (b's to D_a, a's to D_b), r_ab = (dx, dy,
    dz), ir = 1/(r^2 + eta^2): ddt_pair on each side, the common factors computed once (the
    symmetric pair loop)."""
    rho_ab, rho_ba = hydrostatic_part(ddt, dx, dy, dz)
    k = -ddt.c * F * r2 * ir
    return k * ((rho_b - rho_a) - rho_ab) * V_b, k * ((rho_a - rho_b) - rho_ba) * V_a


@shared(inline=True)
def ddt_pair(ddt, dx, dy, dz, r2, ir, F, rho_a, rho_b, V_b):
    """Contribution of neighbour b to D_a [kg/m^3/s]: b's side of ddt_pairs."""
    return ddt_pairs(ddt, dx, dy, dz, r2, ir, F, rho_a, rho_b, 0.0, V_b)[0]
