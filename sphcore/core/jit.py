"""Central numba settings: every jitted function in sphcore is cached on disk so that workflow
steps (new processes) do not recompile; `pjit` adds thread parallelism over particles.

numba checks a cached function only against the file it is defined in, not against the files of
the helpers it inlines (the kernels, the viscosity and DDT formulas are overloads inlined into
the pair loop): after an edit of such a helper, the pair loop would load stale machine code.
So the cache lives in a directory named after a digest of all of sphcore's sources,
NUMBA_CACHE_DIR/numba-DIGEST (default ~/.cache/sphcore/numba-DIGEST): any change of the code
starts a fresh cache, and unchanged code shares it between processes and jobs."""

import functools
import hashlib
import os
import time
from pathlib import Path

import numba
from numba import types
from numba.core import event
from numba.extending import overload


def _source_digest() -> str:
    root = Path(__file__).resolve().parents[1]  # the whole package, not only core/
    h = hashlib.sha1()
    for f in sorted(root.rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _use_cache_for_these_sources():
    name = f"numba-{_source_digest()}"
    given = os.environ.get("NUMBA_CACHE_DIR")
    base = Path(given) if given else Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "sphcore"
    path = base if base.name == name else base / name  # a child process inherits the resolved one
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    numba.config.reload_config()


_use_cache_for_these_sources()

jit = functools.partial(numba.njit, cache=True, error_model="numpy")
pjit = functools.partial(numba.njit, cache=True, parallel=True, error_model="numpy")


def set_threads(n: int | None) -> int:
    """Use `n` numba threads (None: all available); returns the number in use."""
    if n is not None:
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
    return numba.get_num_threads()


class CompileClock:
    """`with CompileClock() as clock:` ... `clock.seconds()` gives (wall, compiling): the wall
    seconds since the block began and, of them, the seconds numba spent compiling (its
    outermost numba:compile events; loading from the cache is not compiling). What a job
    costs without the compilation that an empty cache adds to it."""

    def __enter__(self):
        self._recording = event.install_recorder("numba:compile")
        self._recorder = self._recording.__enter__()
        self._t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        return self._recording.__exit__(*exc)

    def seconds(self):
        depth, began, compiling = 0, 0.0, 0.0
        for stamp, ev in self._recorder.buffer:  # nested events (a callee compiled with its caller) count once
            if ev.is_start:
                if depth == 0:
                    began = stamp
                depth += 1
            elif ev.is_end:
                depth -= 1
                if depth == 0:
                    compiling += stamp - began
        return time.perf_counter() - self._t0, compiling


def shared(f=None, *, inline=False):
    """Decorator: physics written once for the CPU loops and the GPU kernels. f stays a plain
    Python function (so numba's CUDA simulator runs it as it is) and is what jitted code calls
    under its name, on the CPU and in CUDA kernels (a generic overload, compiled on its own so
    that its `if term is not None:` branches are pruned for the term types it is called with).
    Compiled on its own, it is a call: cheap in a loop that does much per call (a wall
    particle's ghost node), dear in a short loop that would otherwise be optimised as a whole
    (the Verlet update ran at a quarter of its speed while its exclusion test was a call).
    `@shared(inline=True)`: inlined where it is called, for such hot helpers with no None to
    prune. Each inlined site is typed again: inlining every helper doubled the compile time of
    the mDBC update (7.9 -> 15.5 s), so inline where a measurement shows that it pays.
    A helper that prunes a None cannot be an inlined overload (its None branch would be typed):
    a CPU loop calls jit(inline="always")(f) instead, a handle inlined before typing."""
    if f is None:
        return functools.partial(shared, inline=inline)

    @overload(f, **({"inline": "always"} if inline else {}))
    @functools.wraps(f)
    def _as_itself(*args):
        return f

    return f


def term_class(t):
    """The namedtuple class behind a term's numba type (None for an absent term): what the
    overloads of a term's formulas dispatch on at compile time."""
    return t.instance_class if isinstance(t, types.BaseNamedTuple) else None


def class_of(term):
    """The class of a term value in plain Python (None for an absent term): term_class's twin
    where the formulas run uncompiled (the CUDA simulator)."""
    return None if term is None else type(term)


def by_term(formulas: dict):
    """Decorator for a stub f(term, ...) that runs formulas[class of term](term, ...): chosen at
    compile time in jitted code (an inlined overload, so the pair loop holds no test of which
    formula is in use), by the value's class in plain Python."""

    def register(stub):
        @functools.wraps(stub)
        def pick(term, *args):
            return formulas[class_of(term)](term, *args)

        @overload(pick, inline="always")
        @functools.wraps(stub)
        def _pick(term, *args):
            return formulas.get(term_class(term))

        return pick

    return register


def type_flag(predicate):
    """Decorator for a stub f(term): in jitted code f(term) is the constant predicate(term's
    class), so `if f(term):` is decided at compile time; in plain Python it is
    predicate(class_of(term))."""

    def register(stub):
        @functools.wraps(stub)
        def flag(term):
            return bool(predicate(class_of(term)))

        @overload(flag, inline="always")
        def _flag(term):
            value = bool(predicate(term_class(term)))

            def impl(term):
                return value

            return impl

        return flag

    return register
