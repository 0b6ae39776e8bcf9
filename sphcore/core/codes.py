"""Particle kinds and status codes shared by the core, the I/O and the analysis."""

import re

import numpy as np

FLUID = 0
FIXED = 1  # fixed boundary
MOVING = 2  # moving boundary (prescribed motion)

KIND_NAMES = {FLUID: "fluid", FIXED: "fixed boundary", MOVING: "moving boundary"}

ACTIVE = 0
OUT_RHO = 1  # density left [rho_min, rho_max]
OUT_POS = 2  # position left the domain
OUT_MOVE = 3  # moved more than 0.9 cell in one step

STATUS_NAMES = {ACTIVE: "active", OUT_RHO: "density out of limits", OUT_POS: "left the domain", OUT_MOVE: "moved over 0.9 cell in one step"}
# the slots of an open boundary's particle pool (openbc/): neither counts as an exclusion
LEFT = 4  # left through an open boundary (the slot is free for the zone to reuse)
FREE = 5  # a free slot, never used yet
EXCLUDED = (OUT_RHO, OUT_POS, OUT_MOVE)


def word(name: str) -> str:
    """A code's name as one word, for CF flag meanings and attribute names ("moved over 0.9 cell
    in one step" -> "moved_over_0p9_cell_in_one_step")."""
    return re.sub("[^a-z0-9]+", "_", name.replace(".", "p"))


# CF flag meanings of every status (the open boundaries' slots too) and kind code, for the outputs
STATUS_FLAGS = {c: word(n) for c, n in {**STATUS_NAMES, LEFT: "left through an open boundary", FREE: "free slot"}.items()}
KIND_FLAGS = {k: word(n) for k, n in KIND_NAMES.items()}


def holds_particle(status):
    """Per slot (an array of status codes), whether it holds a particle of the run: neither a free
    slot of an open boundary (FREE) nor one whose particle left through it (LEFT)."""
    return (np.asarray(status) != FREE) & (np.asarray(status) != LEFT)
