"""Central numba settings: every jitted function in sphcore is cached on disk so that workflow
steps (new processes) do not recompile; `pjit` adds thread parallelism over particles."""
import functools

import numba
from numba import types
from numba.extending import overload

jit = functools.partial(numba.njit, cache=True, error_model="numpy")
pjit = functools.partial(numba.njit, cache=True, parallel=True, error_model="numpy")


def set_threads(n: int | None) -> int:
    """Use `n` numba threads (None: all available); returns the number in use."""
    if n is not None:
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
    return numba.get_num_threads()


def term_class(t):
    """The namedtuple class behind a term's numba type (None for an absent term): what the
    overloads of a term's formulas dispatch on at compile time."""
    return t.instance_class if isinstance(t, types.BaseNamedTuple) else None


def type_flag(predicate):
    """Decorator for a jitted-only stub f(term): in jitted code f(term) is the constant
    predicate(term's class), so `if f(term):` is decided at compile time."""
    def register(stub):
        @overload(stub, inline="always")
        def _flag(term):
            value = bool(predicate(term_class(term)))

            def impl(term):
                return value
            return impl
        return stub
    return register
