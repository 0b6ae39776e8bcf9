"""Central numba settings: every jitted function in sphcore is cached on disk so that workflow
steps (new processes) do not recompile; `pjit` adds thread parallelism over particles."""
import functools

import numba

jit = functools.partial(numba.njit, cache=True, error_model="numpy")
pjit = functools.partial(numba.njit, cache=True, parallel=True, error_model="numpy")


def set_threads(n: int | None) -> int:
    """Use `n` numba threads (None: all available); returns the number in use."""
    if n is not None:
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
    return numba.get_num_threads()
