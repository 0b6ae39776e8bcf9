"""HDF5 checkpoints (h5py): the exact state needed to continue a run bit for bit."""
from pathlib import Path

import h5py
import numpy as np


def save(path, arrays: dict, attrs: dict):
    """Write arrays and scalar/str attributes to path, atomically (temporary name, rename)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with h5py.File(tmp, "w") as f:
        for k, v in arrays.items():
            f.create_dataset(k, data=v)
        for k, v in attrs.items():
            f.attrs[k] = v
    tmp.replace(path)


def load(path):
    """(arrays, attrs) of a checkpoint."""
    with h5py.File(path, "r") as f:
        arrays = {k: np.array(f[k]) for k in f.keys()}
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
    return arrays, attrs
