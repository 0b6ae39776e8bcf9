"""Hard cases that must stay numerically stable: no NaN, no exclusion at all, no fluid through a
wall, densities within the limits. The open dam-break tanks get walls and a domain top far above
the splash, so no particle can leave over them: any excluded particle is a failure, reported with
where it went."""

import numpy as np
import pytest

from ..conftest import run_scene


def check_contained(st, lo, hi, dim, dp, shift=None, open_top=False):
    """At every snapshot: no excluded fluid (else say where each one left, and when), and the
    active fluid no further than dp/2 beyond the tank's wall interfaces [lo, hi] (the box the
    walls enclose; an open top is not a wall), in the frame of the tank when it moves by shift
    (time, 3). Finite positions and densities within [700, 1300]."""
    fluid = st.kind.values == 0
    status = st.status.values[:, fluid]
    pos = st.pos.values if shift is None else st.pos.values - shift[:, None, :dim]
    pos = pos[:, fluid]
    out = np.flatnonzero((status != 0).any(0))
    where = [
        (
            float(st.time.values[int(np.argmax(status[:, k] != 0))]),
            np.round(pos[int(np.argmax(status[:, k] != 0)), k], 3).tolist(),
            int(status[:, k].max()),
        )
        for k in out
    ]
    assert not len(out), f"{len(out)} fluid particles excluded (t, where, status code): {where[:10]}"
    assert np.isfinite(pos).all() and np.isfinite(st.rho.values).all()
    for d in range(dim):
        below = lo[d] - pos[..., d]
        above = pos[..., d] - hi[d]
        worst = max(below.max(), -np.inf if (open_top and d == dim - 1) else above.max())
        assert worst <= 0.5 * dp, f"fluid {worst / dp:.2f} dp beyond a wall interface along axis {'xyz'[d]}"
    rho = st.rho.values[:, fluid]
    assert rho.min() >= 700 and rho.max() <= 1300


# the dam-break tank's walls raised from 3 m to 6 m and the domain top to 8 m: the splash up the
# walls (over 3 m at t = 1.7 and 2.4 s) stays in the tank
HIGH_WALLS = ["geometry[0].max=[4.0, 6.0]", "domain.max=[4.2, 8.0]"]


@pytest.mark.slow  # the default suite under 15 minutes (README: pytest -m slow)
def test_violent_dambreak_2d_to_3s(tmp_path):
    s, st, mon = run_scene(tmp_path, "dambreak_2d", ["time.tmax=3.0", "time.output_interval=0.1", *HIGH_WALLS], dp=0.05)
    print(s.text())
    check_contained(st, (0.0, 0.0), (4.0, 6.0), 2, 0.05, open_top=True)
    assert np.isfinite(mon.kinetic_energy.values).all()
    assert s.t_end >= 3.0 and int(mon.excluded_count.values[-1]) == 0


def test_dambreak_3d(tmp_path):
    s, st, mon = run_scene(tmp_path, "dambreak_3d", ["time.tmax=0.6", "time.output_interval=0.1", "domain.max=[1.75, 0.82, 2.0]"], dp=0.05)
    print(s.text())
    check_contained(st, (0.0, 0.0, 0.0), (1.6, 0.67, 0.6), 3, 0.05, open_top=True)
    # the front has left the column (0.4 m) and runs along the tank
    assert float(mon.front.values[-1]) > 0.9


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_mdbc_dambreak_to_T8(tmp_path):
    # T = t sqrt(2 g / a) = 8 with a = 1 m: t = 1.81 s; mDBC no-slip walls (slip 2)
    dp = 0.05
    s, st, mon = run_scene(
        tmp_path,
        "dambreak_2d",
        ["time.tmax=1.81", "time.output_interval=0.05", *HIGH_WALLS, "boundary.default.method=mdbc", "boundary.default.slip=2"],
        dp=dp,
    )
    print(s.text())
    check_contained(st, (0.0, 0.0), (4.0, 6.0), 2, dp, open_top=True)
    assert np.isfinite(mon.kinetic_energy.values).all() and s.t_end >= 1.81


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_resonant_sloshing_tank_10_periods(tmp_path):
    # the tank moves as x = 0.005 sin(2 pi f1 t) at its first natural frequency for 10 periods
    dp, f, A = 0.05, 0.8462, 0.005
    s, st, mon = run_scene(tmp_path, "sloshing_2d", ["time.output_interval=0.05", "fluid.coefsound=10"], dp=dp)
    print(s.text())
    shift = np.zeros((len(st.time), 3))
    shift[:, 0] = A * np.sin(2 * np.pi * f * st.time.values)
    check_contained(st, (0.0, 0.0), (1.0, 1.0), 2, dp, shift=shift)
    T1 = 1 / f
    swing = [float(np.ptp(mon.eta_left.values[(mon.time.values >= k * T1) & (mon.time.values < (k + 1) * T1)])) for k in range(10)]
    print("sloshing: elevation swing at x = 0.05 m per period [m]", np.round(swing, 3))
    assert swing[-1] > 3 * swing[0]  # the resonance builds up
    assert sum(s.excluded.values()) == 0


@pytest.mark.slow  # moved out of the default suite to keep it under 15 minutes
def test_piston_wavemaker_makes_waves(tmp_path):
    # the piston (mk 1, x = 0.03 sin(2 pi 0.8 t)) pushes waves down the flume towards the beach
    dp = 0.04
    s, st, mon = run_scene(tmp_path, "wavemaker_2d", ["time.tmax=4.0", "time.output_interval=0.05", "domain.max=[6.2, 3.0]"], dp=dp)
    print(s.text())
    fl = st.kind.values == 0
    active = st.status.values[:, fl] == 0
    x = st.pos.values[:, fl, 0]
    face = st.pos.values[:, st.mk.values == 1, 0].max(1) + 0.5 * dp  # the piston's interface
    assert (np.where(active, x, np.inf).min(1) > face - 0.5 * dp).all(), "fluid through the piston"
    check_contained(st, (-0.1, 0.0), (6.0, 0.8), 2, dp, open_top=True)
    late = mon.time.values > 2.0
    swing = float(np.ptp(mon.eta_1m.values[late]))
    print(f"wavemaker: wave height at x = 1 m after t = 2 s: {swing:.3f} m")
    assert swing > 0.03  # the piston stroke is 0.06 m in 0.4 m of water


def test_pitching_tank_rotates_walls_and_normals(tmp_path):
    # the sloshing tank pitching about its floor centre, theta = 0.05 sin(2 pi f1 t), for 2 periods;
    # in the tank's own frame the fluid stays inside and the walls are back where they started
    dp, f, a = 0.05, 0.8462, 0.05
    s, st, mon = run_scene(
        tmp_path,
        "sloshing_2d",
        [
            "time.tmax=2.4",
            "time.output_interval=0.05",
            "fluid.coefsound=10",
            f"motion=[{{mk: [0], type: rotation, center: [0.5, 0.0], amplitude: {a}, frequency: {f}}}]",
        ],
        dp=dp,
    )
    print(s.text())
    theta = a * np.sin(2 * np.pi * f * st.time.values)
    c, sn = np.cos(-theta)[:, None], np.sin(-theta)[:, None]
    x, y = st.pos.values[..., 0] - 0.5, st.pos.values[..., 1]
    body = st.copy()
    body["pos"] = (("time", "particle", "component"), np.stack([0.5 + c * x - sn * y, sn * x + c * y], axis=-1))
    check_contained(body, (0.0, 0.0), (1.0, 1.0), 2, dp)
    # the walls moved rigidly: in the body frame every wall particle is back at its start
    wall = st.kind.values != 0
    assert np.allclose(body.pos.values[:, wall], st.pos.values[0, wall][None], atol=1e-9)
    assert sum(s.excluded.values()) == 0
