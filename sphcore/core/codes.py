"""Particle kinds and status codes shared by the core, the I/O and the analysis."""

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
# CF flag meanings (one word each) of every status and kind code, for the outputs
STATUS_FLAGS = {
    ACTIVE: "active",
    OUT_RHO: "density_out_of_limits",
    OUT_POS: "left_the_domain",
    OUT_MOVE: "moved_over_0p9_cell_in_one_step",
    LEFT: "left_through_an_open_boundary",
    FREE: "free_slot",
}
KIND_FLAGS = {FLUID: "fluid", FIXED: "fixed_boundary", MOVING: "moving_boundary"}


def holds_particle(status):
    """Per slot (an array of status codes), whether it holds a particle of the run: neither a free
    slot of an open boundary (FREE) nor one whose particle left through it (LEFT)."""
    return (np.asarray(status) != FREE) & (np.asarray(status) != LEFT)
