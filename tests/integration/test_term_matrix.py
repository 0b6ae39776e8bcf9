"""Every switchable term is time-stepped: a 0.1 s dam break at coarse dp per row of a matrix
over the scene options (each value at least once, each integrator with each wall condition;
TrixiParticles' style of covering options). Each row must stay finite with no exclusion, and
its pair forces must be antisymmetric: over the fluid alone, sum_a m_a dv_a/dt = 0 (the pair
terms without shifting's ALE part, which is not antisymmetric)."""

import numpy as np
import pytest

from sphcore.core.codes import ACTIVE, FLUID
from sphcore.core.neighbours import sort_by_cell
from sphcore.core.state import State
from sphcore.physics.forces import Rates, count_fluid, interact
from sphcore.physics.shifting import pair_term

WALLS = {
    "dbc": [],
    "mdbc1": ["boundary.default.method=mdbc", "boundary.default.slip=1"],
    "mdbc2": ["boundary.default.method=mdbc", "boundary.default.slip=2"],
    "mdbc3": ["boundary.default.method=mdbc", "boundary.default.slip=3"],
    "mdbc11": ["boundary.default.method=mdbc", "boundary.default.slip=11"],
    "mdbc2_nopen": ["boundary.default.method=mdbc", "boundary.default.slip=2", "boundary.default.no_penetration=true"],
}
VISC = {
    "artificial": ["physics.viscosity.model=artificial", "physics.viscosity.alpha=0.02"],
    "laminar": ["physics.viscosity.model=laminar", "physics.viscosity.nu=1.0e-4"],
    "none": ["physics.viscosity.model=none"],
}
DDT = {k: [f"physics.density_diffusion.model={k}"] for k in ("none", "molteni", "fourtakas", "fourtakas_full")}
KERNEL = {
    "wendland": ["sph.kernel=wendland"],
    "cubic": ["sph.kernel=cubic"],
    "cubic_tensile": ["sph.kernel=cubic", "sph.tensile_correction=true"],
}
SHIFT = {
    "noshift": ["physics.shifting.model=none"],
    "fickian": ["physics.shifting.model=fickian"],
    "advanced": ["physics.shifting.model=advanced"],
    "advanced_ale": ["physics.shifting.model=advanced", "physics.shifting.ale=true"],
    "fickian_walls_stop": ["physics.shifting.model=fickian", "physics.shifting.particles=away_from_walls"],
    "advanced_fluid_only": ["physics.shifting.model=advanced", "physics.shifting.neighbours=fluid"],
}
# integrator x wall condition in full; the other options cycle so that each value occurs (each
# shifting option with each integrator)
ROWS = [
    (integ, wall, list(VISC)[k % 3], list(DDT)[k % 4], list(KERNEL)[(k // 2) % 3], list(SHIFT)[(k + k // 6) % 6])
    for k, (integ, wall) in enumerate((i, w) for w in WALLS for i in ("symplectic", "verlet"))
]


# the default suite steps these rows: every value of every option, every wall condition and
# both integrators; the other five complete integrator x wall condition and are `slow` (each
# row compiles its own pair loop, 15-40 s)
DEFAULT_ROWS = (1, 3, 4, 7, 9, 10, 11)
PARAMS = [pytest.param(*r, id="-".join(r), marks=() if k in DEFAULT_ROWS else pytest.mark.slow) for k, r in enumerate(ROWS)]


def test_the_matrix_covers_every_value():
    default = [ROWS[k] for k in DEFAULT_ROWS]
    for rows in (ROWS, default):
        for col, values in ((1, WALLS), (2, VISC), (3, DDT), (4, KERNEL), (5, SHIFT)):
            assert {r[col] for r in rows} == set(values)
        assert {r[0] for r in rows} == {"symplectic", "verlet"}
    assert len({(r[0], r[1]) for r in ROWS}) == 2 * len(WALLS)


def internal_force(run):
    """sum_a m_a dv_a/dt over the active fluid alone (walls removed) and sum_a m_a |dv_a/dt|.

    The pair loop gets the run's wall and shifting terms (their arrays cut to the fluid) and
    the run's kinds of rates, so that it is the loop the run compiled, not a second one (4-5 s
    a row): between fluid particles those terms change no acceleration (the walls' act on
    boundary neighbours only, shifting's sums go to shift_sums)."""
    st, m, stepper = run.state, run.model, run.stepper
    keep = (st.kind == FLUID) & (st.status == ACTIVE)
    pos = st.pos[keep]
    order, cells = sort_by_cell(pos, np.ones(len(pos), bool), m.grid)
    cut = lambda a: a[keep][order] if isinstance(a, np.ndarray) else a  # noqa: E731
    walls = stepper.walls.term(st) if stepper.walls is not None else None
    shift = pair_term(m.shifting, st)
    walls, shift = (None if t is None else type(t)(*map(cut, t)) for t in (walls, shift))
    pos, vel, rho, p, mass, kind = (cut(a) for a in (st.pos, st.vel, st.rho, st.p, st.mass, st.kind))
    n = len(rho)
    nfluid = np.zeros(n + 1, np.int64)
    count_fluid(kind, nfluid)
    fluid = State.from_particles(pos, vel, rho, mass, kind, np.zeros(n))
    fluid.p = p
    r = stepper.rates
    rates = Rates(*(None if a is None else np.zeros((n, *a.shape[1:])) for a in r))
    interact(fluid, cells, nfluid, m.pair_terms(walls, shift), rates)
    f = mass[:, None] * rates.ace
    return f.sum(0), np.abs(f).sum(0)


@pytest.mark.parametrize("integ, wall, visc, ddt, kernel, shift", PARAMS)
def test_term_row_is_stable_and_antisymmetric(tmp_path, integ, wall, visc, ddt, kernel, shift):
    from sphcore.config.scene import load_scene
    from sphcore.run.loop import Run

    from ..conftest import SCENES

    # at dp 0.1 the walls' ceil(2h/dp) layers need a wider domain than the scene's
    sc = load_scene(
        SCENES / "dambreak_2d.yaml",
        [
            "output.vtk=false",
            "time.tmax=0.1",
            "time.output_interval=0.05",
            "domain={min: [-0.5, -0.5], max: [4.5, 3.5]}",
            f"time.integrator={integ}",
            *WALLS[wall],
            *VISC[visc],
            *DDT[ddt],
            *KERNEL[kernel],
            *SHIFT[shift],
        ],
        dp=0.1,
    )
    run = Run(sc, tmp_path / "r")
    s = run.run()
    terms = run.model.term_names()
    assert terms["viscosity"] == {"artificial": "Artificial", "laminar": "Laminar", "none": "none"}[visc]
    assert (terms["mdbc"] == "on") == (wall != "dbc")
    assert sum(s.excluded.values()) == 0, s.excluded
    st = run.state
    assert np.isfinite(st.pos).all() and np.isfinite(st.vel).all() and np.isfinite(st.rho).all()
    assert float(np.abs(st.vel[st.kind == FLUID]).max()) > 0.5  # the column has started to collapse
    net, scale = internal_force(run)
    assert terms["shifting"] == {"noshift": "none", "advanced_ale": "advanced+ale"}.get(shift, shift.split("_")[0])
    print(f"{integ}/{wall}/{visc}/{ddt}/{kernel}/{shift}: {s.steps} steps; net internal force {net[:2]} of {scale[:2]}")
    assert (np.abs(net) <= 1e-12 * scale.max()).all()
