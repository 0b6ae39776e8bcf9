"""The walls of a scene as one model: `make_walls` gives None for plain DBC walls (their density
comes from continuity in the pair loop; nothing else to do), or an `MdbcWalls` that updates the
walls from their ghost nodes before each interaction and hands the pair loop its wall term.

Per-particle wall data live in the state's aux arrays, so that they are sorted and checkpointed
with the particles: bmode (mode per particle: 0 DBC, else the mDBC slip mode), nopen (the wall
asks for no-penetration), normal (N, 3) and normal_dist (N,) [m] (zero away from mDBC walls).
"""

from collections import namedtuple

import numpy as np
from numba import get_num_threads

from sphcore.config.scene import SceneError
from sphcore.core.kernels import as_any
from sphcore.walls.conditions import boundary_arrays, uses_mdbc
from sphcore.walls.ghosts import Mdbc, mdbc_update
from sphcore.walls.normals import check_normals, compute_normals

# What the pair loop sees of mDBC walls (physics/forces.py): tvel (N, 3) velocity seen by the
# viscous terms [m/s], off (N,) bool dry (mass 0), ghost (N,) bool density from a ghost node;
# the no-penetration gates (physics/no_penetration.py): nopen (N,) bool, normal (N, 3),
# ndist (N,) [m], dp [m].
Walls = namedtuple("Walls", ["tvel", "off", "ghost", "nopen", "normal", "ndist", "dp"])


class MdbcWalls:
    """mDBC walls (English et al. 2022) of a model over a state; see the module docstring.
    `npen` (N, 3) [m/s] collects the no-penetration corrections of the pair loop, None unless
    some wall asks for them."""

    def __init__(self, scene, model, state, reference=None):
        """Per-particle modes from the scene's conditions; normals (computed at the `reference`
        positions, default the state's, unless the state has them already)."""
        a = state.aux
        a["bmode"], a["nopen"] = boundary_arrays(scene, state.mk, state.kind)
        if "normal" not in a:
            ref = state.pos if reference is None else reference
            a["normal"], a["normal_dist"] = compute_normals(scene, ref, state.kind, 2.0 * model.h)
        self.model = model
        self.constants = Mdbc(model.dp, model.c0, model.eos.rho0, model.limits.g)
        n = len(state.rho)
        self.tvel, self.off, self.ghost = np.zeros((n, 3)), np.zeros(n, bool), np.zeros(n, bool)
        self.npen = np.full((n, 3), np.nan) if a["nopen"].any() else None

    def update(self, state, cells, nfluid, with_mode1=True):
        """Wall densities, pressures and slip velocities of the sorted state from the ghost nodes
        (mode 1 only when with_mode1: the symplectic corrector keeps its integrated density);
        nfluid: (N + 1,) fluid among the first k sorted particles (physics.forces.count_fluid)."""
        m, a = self.model, state.aux
        mdbc_update(
            state.pos,
            state.vel,
            state.rho,
            state.p,
            state.mass,
            state.kind,
            a["bmode"],
            a["normal"],
            a["normal_dist"],
            a.get("wall_acc"),
            cells,
            nfluid,
            m.grid,
            as_any(m.kernel),  # one compiled update for both kernels (core/kernels.py)
            m.eos,
            self.constants,
            m.dim,
            with_mode1,
            get_num_threads(),  # an argument: read in the loop, it would keep numba from caching it
            self.tvel,
            self.off,
            self.ghost,
        )

    def term(self, state) -> Walls:
        """The pair loop's wall term over the state's current order."""
        a = state.aux
        return Walls(self.tvel, self.off, self.ghost, a["nopen"], a["normal"], a["normal_dist"], self.model.dp)

    def check(self, scene, state, report_dir):
        """Refuse normals that cannot run (docs/physics.md §10): write the normals report into
        report_dir and raise a SceneError that names the problems and the file to open."""
        a = state.aux
        chk = check_normals(scene, state.pos, state.kind, a["normal"], a["normal_dist"], self.model.h, a["bmode"] > 0)
        if chk.ok:
            return
        from sphcore.walls.report import write_normals_files

        files = write_normals_files(
            report_dir, scene, state.pos, state.kind, state.mk, a["normal"], a["normal_dist"], a["bmode"], chk, False, a.get("zone")
        )
        what = "; ".join(
            f"{k} {chk.PROBLEMS[name]} (mk {sorted(set(state.mk[getattr(chk, name)].tolist()))})" for name, k in chk.count().items() if k
        )
        raise SceneError(
            scene.source,
            "boundary",
            f"the mDBC normals cannot run: {what}; open {files[0]} in ParaView (array 'problem'), or run `sphcore normals` on the scene",
        )


def make_walls(scene, model, state, reference=None):
    """The scene's wall model over `state`: None when every wall is plain DBC, else MdbcWalls."""
    return MdbcWalls(scene, model, state, reference) if uses_mdbc(scene) else None
