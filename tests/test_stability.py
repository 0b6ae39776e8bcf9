"""Hard cases that must stay numerically stable: no NaN, no fluid through a wall, densities
within the limits, exclusions reported (never a crash)."""
import numpy as np

from .conftest import run_scene


def check_contained(st, lo, hi, dim):
    active = st.status.values == 0
    fluid = st.kind.values == 0
    pos = st.pos.values
    assert np.isfinite(pos).all() and np.isfinite(st.rho.values).all()
    for d in range(dim):
        inside = (pos[..., d] >= lo[d]) & (pos[..., d] <= hi[d])
        assert inside[:, fluid][active[:, fluid]].all(), f"fluid through a wall along axis {d}"
    rho = st.rho.values[:, fluid][active[:, fluid]]
    assert rho.min() >= 700 and rho.max() <= 1300


def test_violent_dambreak_2d_to_3s(tmp_path):
    s, st, mon = run_scene(tmp_path, "dambreak_2d", ["time.tmax=3.0", "time.output_interval=0.1"], dp=0.05)
    print(s.text())
    check_contained(st, (0.0, 0.0), (4.0, 3.5), 2)
    assert np.isfinite(mon.kinetic_energy.values).all()
    assert s.t_end >= 3.0 and sum(s.excluded.values()) == int(mon.excluded_count.values[-1])


def test_dambreak_3d(tmp_path):
    s, st, mon = run_scene(tmp_path, "dambreak_3d", ["time.tmax=0.6", "time.output_interval=0.1"], dp=0.05)
    print(s.text())
    check_contained(st, (0.0, 0.0, 0.0), (1.6, 0.67, 0.8), 3)
    # the front has left the column (0.4 m) and runs along the tank
    assert float(mon.front.values[-1]) > 0.9
