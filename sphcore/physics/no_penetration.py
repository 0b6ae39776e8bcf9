"""The no-penetration correction of mDBC walls (English et al. 2022, as in DualSPHysics 5.4;
docs/physics.md §10), one pair contribution of the pair loop, dp-normalised.

For fluid a within 1.25 dp of a first-layer wall particle b (2d < 1.75 dp) whose normal distance
r_ab . n is below 0.75 (2d), each axis k with |n_k| > 1e-3 on which a approaches the wall gets
    dv_k = -(3 - 4 max(r_ab . n / dp, 0.25)) u_k n_k^2,   u = v_a - v_b,
averaged over the walls that apply. The factor grows from 0 at 0.75 dp to 2 (a reflection) at
0.25 dp and stays 2 deeper in the gap and behind the wall particle (r_ab . n < 0), so the deeper
a particle is, the harder it is pushed back. The integrator replaces the corrected components
of the velocity (core/integrators.py).
"""

import math

from sphcore.core.jit import shared

NO_SUMS = (0.0, 0.0, 0.0, 0, 0, 0)  # what a fluid particle's gather starts its sums from


@shared(inline=True)
def no_penetration(sums, normal, ndist, dp, j, dx, dy, dz, r2, ux, uy, uz):
    """The sums (dv_x, dv_y, dv_z [m/s], and on how many walls each axis counts) of fluid a's
    correction with wall particle j's contribution added: j's unit normal and distance [m] to
    the interface, r_ab = (dx, dy, dz) [m], r2 = |r_ab|^2, u = v_a - v_b [m/s], dp [m]."""
    nx, ny, nz = normal[j, 0], normal[j, 1], normal[j, 2]
    rn = dx * nx + dy * ny + dz * nz
    d2 = 2.0 * ndist[j]
    qx, qy, qz = 0.0, 0.0, 0.0
    kx, ky, kz = 0, 0, 0
    if r2 < (1.25 * dp) ** 2 and d2 < 1.75 * dp and rn < 0.75 * d2:
        # 2 up to 0.25 dp, 0 at 0.75 dp; a corner particle's gate (2d up to 1.75 dp) reaches
        # further, where the factor would turn negative and pull the fluid into the wall
        factor = 3.0 - 4.0 * max(rn / dp, 0.25)
        if factor > 0.0:
            if abs(nx) > 1e-3 and ux * nx < 0.0:
                qx = -(factor * ux * nx * nx)
                kx = 1
            if abs(ny) > 1e-3 and uy * ny < 0.0:
                qy = -(factor * uy * ny * ny)
                ky = 1
            if abs(nz) > 1e-3 and uz * nz < 0.0:
                qz = -(factor * uz * nz * nz)
                kz = 1
    return sums[0] + qx, sums[1] + qy, sums[2] + qz, sums[3] + kx, sums[4] + ky, sums[5] + kz


@shared
def store_no_penetration(i, npen, sums):
    """npen[i] = the corrections summed over the walls that apply (no_penetration's sums),
    averaged per axis [m/s]; NaN on an axis none applies to."""
    npx, npy, npz, ncx, ncy, ncz = sums
    npen[i, 0] = npx / ncx if ncx else math.nan
    npen[i, 1] = npy / ncy if ncy else math.nan
    npen[i, 2] = npz / ncz if ncz else math.nan
