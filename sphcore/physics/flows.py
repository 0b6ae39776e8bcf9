"""Analytic flows: what `initial.flow` imposes at t = 0, and the references the tests compare with.

Taylor-Green vortex (2D, periodic on [0, L]^2, Re = U L / nu), decaying as exp(b t), b = -8 pi^2 nu / L^2:
    u = -U e^(bt) cos(2 pi x/L) sin(2 pi y/L),   v = U e^(bt) sin(2 pi x/L) cos(2 pi y/L),
    p = -rho0 U^2 e^(2bt) (cos(4 pi x/L) + cos(4 pi y/L)) / 4;
max |u| = U e^(bt) and the kinetic energy decays as e^(2bt).
Open channel (laminar, steady): a layer of depth L on a no-slip bed at y = 0 with a free
surface at y = L, driven along x by g_x: u = U (2 y/L - (y/L)^2), U = g_x L^2 / (2 nu) at the
surface; p: none added (the initial density carries the hydrostatic part).
"""

import math

import numpy as np


def taylor_green(pos, U, L, rho0, t=0.0, nu=0.0):
    """Velocity (N, 3) [m/s] and pressure (N,) [Pa] of the Taylor-Green vortex at points pos (N, 3)
    [m] and time t [s] (nu [m^2/s] sets the decay; at t = 0 it plays no part)."""
    k = 2.0 * math.pi / L
    decay = math.exp(-2.0 * k * k * nu * t)
    x, y = pos[:, 0], pos[:, 1]
    vel = np.zeros((len(pos), 3))
    vel[:, 0] = -U * decay * np.cos(k * x) * np.sin(k * y)
    vel[:, 1] = U * decay * np.sin(k * x) * np.cos(k * y)
    p = -rho0 * U * U * decay * decay * (np.cos(2 * k * x) + np.cos(2 * k * y)) / 4.0
    return vel, p


def decay_rate(nu, L):
    """b [1/s] of the Taylor-Green vortex: max|u| ~ exp(b t)."""
    return -8.0 * math.pi**2 * nu / L**2


def open_channel(pos, U, L, rho0):
    """Velocity (N, 3) [m/s] of the laminar open-channel profile (module docstring) and a zero
    pressure (N,) [Pa] at points pos (N, 3) [m]."""
    eta = np.clip(pos[:, 1] / L, 0.0, 1.0)
    vel = np.zeros((len(pos), 3))
    vel[:, 0] = U * (2.0 * eta - eta * eta)
    return vel, np.zeros(len(pos))


FLOWS = {"taylor_green": taylor_green, "open_channel": open_channel}
