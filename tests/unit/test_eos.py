"""Tait EOS round trip and the hydrostatic initial density (docs/physics.md §2; sphcore/data/README.md §2)."""

import numpy as np
import pytest

from sphcore.config.scene import load_scene
from sphcore.physics.eos import density, make_tait, pressure
from sphcore.prepare.model import initial_density, make_model
from sphcore.prepare.particles import build_particles

from ..conftest import SCENES


def test_round_trip():
    eos = make_tait(1000.0, 31.3, 7.0)
    rho = np.linspace(900.0, 1100.0, 101)
    p = pressure(eos, rho, np.empty_like(rho))
    np.testing.assert_allclose(density(eos, p), rho, rtol=1e-14)
    assert eos.B == pytest.approx(31.3**2 * 1000 / 7)


def test_hydrostatic_initial_density_is_the_analytic_profile():
    sc = load_scene(SCENES / "hydrostatic_tank_2d.yaml", dp=0.045)
    parts = build_particles(sc)
    model = make_model(sc, parts.pos, parts.kind)
    rho = initial_density(model, parts.pos, parts.kind)
    fluid = parts.kind == 0
    H, g, eos = 0.9, 9.81, model.eos
    y = parts.pos[fluid, 1]
    # rho(y) = rho0 [1 + rho0 g (H - y)/B]^(1/gamma), free surface at H (validation README §2)
    want = eos.rho0 * (1 + eos.rho0 * g * (H - y) / eos.B) ** (1 / eos.gamma)
    np.testing.assert_allclose(rho[fluid], want, rtol=1e-12)
    # the bottom wall takes the column above it; c0 = 20 sqrt(g H)
    assert model.c0 == pytest.approx(20 * np.sqrt(g * H))
    bottom = (parts.kind != 0) & (parts.pos[:, 1] < 0) & (parts.pos[:, 0] > 0) & (parts.pos[:, 0] < 2)
    assert (rho[bottom] > eos.rho0).all()
