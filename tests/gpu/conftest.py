"""The GPU tests run under numba's CUDA simulator (kernels as plain Python), unless
SPHCORE_TEST_GPU=device asks for the machine's GPU. The simulator is chosen when numba.cuda is
first imported, so here, before any test imports it; the variable is then removed again so
that the command lines the other tests start see no simulator."""

import os
import sys

import numba
import pytest

import sphcore.core.jit  # noqa: F401 (it reloads numba's configuration on import: first)

if os.environ.get("SPHCORE_TEST_GPU") != "device":
    os.environ["NUMBA_ENABLE_CUDASIM"] = "1"
    numba.config.reload_config()
    try:
        from numba import cuda  # noqa: F401 (imported now: the simulator)
    except ImportError:  # a numba without its CUDA target (then numba-cuda is needed): the tests skip
        pass
    del os.environ["NUMBA_ENABLE_CUDASIM"]


@pytest.fixture(autouse=True)
def quick_thread_switches():
    """The simulator runs each GPU thread as a Python thread and polls them from the launching
    one: switching between them every 0.2 ms rather than Python's 5 ms makes its runs about
    3x faster (measured on the 2D tank of test_gpu_stepper.py: 3.5 s a step against 1.1 s)."""
    before = sys.getswitchinterval()
    sys.setswitchinterval(2e-4)
    yield
    sys.setswitchinterval(before)
