"""The particles of a run: one `State` of per-particle arrays in the solver's (cell-sorted) order.

Build one with a named constructor, never field by field:
    State.from_particles(...)   freshly drawn particles (a new run, an initial condition)
    State.from_snapshot(...)    the arrays of a state.nc snapshot (2D arrays padded to 3 columns)
    State.from_checkpoint(...)  the exact arrays of a checkpoint, auxiliary ones included
`idp` gives each particle its stable id; `by_id` puts an array back in id order for the outputs.
`aux` holds the arrays that only some runs need (the integrator's previous step, the walls'
normals and modes, moving walls' reference positions): they are sorted and checkpointed with
the rest.
Never keep a reference to one of its arrays across a sort: `permute` swaps every array with a
spare buffer, so the state (`state.pos`, `state.aux[name]`) is the one place that hands out
the current arrays; look them up there at each use.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import prange

from sphcore.core.jit import pjit
from sphcore.core.neighbours import gather_rows

BASE_FIELDS = ("pos", "vel", "rho", "mass", "kind", "mk", "idp", "status")
# what each integrator keeps of the previous step, and what it starts as
AUX_FIELDS = {"symplectic": ("pos0", "vel0", "rho_prev"), "verlet": ("vel_m1", "rho_m1")}
AUX_START = {"pos0": "pos", "vel0": "vel", "rho_prev": "rho", "vel_m1": "vel", "rho_m1": "rho"}


@dataclass
class State:
    """pos, vel (N, 3) [m, m/s]; rho (N,) [kg/m^3]; mass (N,) [kg]; kind, mk, status (N,) int32;
    idp (N,) int64; p (N,) [Pa], computed from rho at every sort; aux: named (N, ...) arrays."""

    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    mk: np.ndarray
    idp: np.ndarray
    status: np.ndarray
    p: np.ndarray
    aux: dict = field(default_factory=dict)

    @classmethod
    def from_particles(cls, pos, vel, rho, mass, kind, mk) -> State:
        """A state of new particles (copies of the given arrays), ids in the given order, all active."""
        n = len(rho)
        return cls(
            np.array(pos, float),
            np.array(vel, float),
            np.array(rho, float),
            np.broadcast_to(np.asarray(mass, float), (n,)).copy(),
            np.asarray(kind).astype(np.int32),
            np.asarray(mk).astype(np.int32),
            np.arange(n, dtype=np.int64),
            np.zeros(n, np.int32),
            np.zeros(n),
        )

    @classmethod
    def from_snapshot(cls, arrays: dict, dim: int) -> State:
        """A state from the arrays of one state.nc snapshot (in id order; pos/vel with dim columns)."""
        n = len(arrays["kind"])
        pos, vel = np.zeros((n, 3)), np.zeros((n, 3))
        pos[:, :dim], vel[:, :dim] = arrays["pos"], arrays["vel"]
        st = cls.from_particles(pos, vel, arrays["rho"], arrays["mass"], arrays["kind"], arrays["mk"])
        st.status = arrays["status"].astype(np.int32)
        if "zone" in arrays:  # a run with open boundaries
            st.aux["zone"] = arrays["zone"].astype(np.int32)
            st.aux["serial"] = arrays["serial"].astype(np.int64)
        return st

    @classmethod
    def from_checkpoint(cls, arrays: dict) -> State:
        """A state from a checkpoint's arrays, exactly as saved (order, ids, auxiliary arrays)."""
        aux = {k: v for k, v in arrays.items() if k not in BASE_FIELDS}
        return cls(**{k: arrays[k] for k in BASE_FIELDS}, p=np.zeros(len(arrays["rho"])), aux=aux)

    def for_integrator(self, integrator: str) -> State:
        """Add the integrator's arrays of the previous step that are missing (as copies of the
        current ones); returns self."""
        for k in AUX_FIELDS[integrator]:
            if k not in self.aux:
                self.aux[k] = getattr(self, AUX_START[k]).copy()
        return self

    def fields(self) -> dict:
        """Every per-particle array a checkpoint needs to continue the run bit for bit."""
        return {**{k: getattr(self, k) for k in BASE_FIELDS}, **self.aux}

    def __len__(self):
        return len(self.rho)

    def permute(self, order):
        """Reorder every per-particle array by `order`, through reused buffers (no allocation
        after the first call): the base fields and p in one parallel pass, each aux array in
        its own."""
        if not hasattr(self, "_spare"):
            self._spare = {}
        keys = BASE_FIELDS + ("p",)
        now = [getattr(self, k) for k in keys]
        spares = [self._spare_of(k, a) for k, a in zip(keys, now)]
        _gather_base(order, *now, *spares)
        for k, a, spare in zip(keys, now, spares):
            self._spare[k] = a
            setattr(self, k, spare)
        for k in list(self.aux):
            a = self.aux[k]
            spare = self._spare_of("aux_" + k, a)
            gather_rows(order, a, spare)
            self._spare["aux_" + k] = a
            self.aux[k] = spare

    def _spare_of(self, key, a):
        """The spare buffer for array a (kept under key), made when missing or of another shape."""
        spare = self._spare.get(key)
        if spare is None or spare.shape != a.shape or spare.dtype != a.dtype:
            spare = np.empty_like(a)
        return spare

    def nbytes(self) -> int:
        """Bytes held by the state's arrays, the sort's spare buffers included."""
        spare = getattr(self, "_spare", {})
        return sum(a.nbytes for a in [self.p, *self.fields().values(), *spare.values()])

    def by_id(self, a):
        """Array `a` (in solver order) reordered by particle id."""
        out = np.empty_like(a)
        out[self.idp] = a
        return out


@pjit
def _gather_base(order, pos, vel, rho, mass, kind, mk, idp, status, p, pos_, vel_, rho_, mass_, kind_, mk_, idp_, status_, p_):
    """The base fields and p in `order` (row k = row order[k]), into the second set of arrays,
    in one parallel pass: one pass per array paid numba's dispatch and launch nine times
    (96 us a sort of the 2D dam break's 5,502 particles, on 1 thread or 2)."""
    for k in prange(order.size):
        o = order[k]
        for d in range(3):
            pos_[k, d] = pos[o, d]
            vel_[k, d] = vel[o, d]
        rho_[k] = rho[o]
        mass_[k] = mass[o]
        kind_[k] = kind[o]
        mk_[k] = mk[o]
        idp_[k] = idp[o]
        status_[k] = status[o]
        p_[k] = p[o]
