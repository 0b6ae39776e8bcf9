"""The GPU stepper: a run's particles on one NVIDIA GPU through numba-cuda (`sphcore run --device
gpu`). The physics is core/'s and physics/'s own shared functions (core/jit.py `shared`), called
by the kernels here as by the CPU loops; what is here is what only a GPU needs: the cell sort,
the scans and reductions, the launches and the transfers. device.py says whether a run can go
onto a GPU; stepper.py is the stepper."""
