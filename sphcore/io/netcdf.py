"""netCDF4 files appended one record at a time along an unlimited `time` dimension.

The file is written under `<name>.part` and renamed when the run completes, so an interrupted
run never leaves a file that looks complete. Files open with `xarray.open_dataset`.
"""

from pathlib import Path

import netCDF4
import numpy as np

from sphcore.io import finish, part_name


class Appender:
    """A netCDF file with static variables and variables over the unlimited `time` dim.

    dims: {name: size} for the fixed dims; static: {name: (dims, array, attrs)};
    series: {name: (dims, dtype, attrs)} with dims starting at 'time'. attrs are the variable's
    attributes (long_name, units, flag_values, ...; a None value is left out). compress:
    zlib-compress the series."""

    def __init__(self, path, dims, static, series, attrs, resume_records=None, compress=False):
        self.path = Path(path)
        self.part = part_name(self.path)
        self.series = series
        if resume_records is not None:
            self._truncate(resume_records)
            self.ds = netCDF4.Dataset(self.part, "a")
            self.n = resume_records
            return
        self.part.parent.mkdir(parents=True, exist_ok=True)
        self.ds = ds = netCDF4.Dataset(self.part, "w", format="NETCDF4")
        ds.createDimension("time", None)
        for name, size in dims.items():
            ds.createDimension(name, size)
        t = ds.createVariable("time", "f8", ("time",))
        # simulated time, not calendar time: CF's "s since <epoch>" would make readers decode it as dates
        t.setncatts({"long_name": "simulated time", "units": "s"})
        for name, (vdims, data, vattrs) in static.items():
            v = ds.createVariable(name, np.asarray(data).dtype, vdims)
            v[:] = data
            v.setncatts({k: x for k, x in vattrs.items() if x is not None})
        for name, (vdims, dtype, vattrs) in series.items():
            fill = np.dtype(dtype).type(np.nan) if np.dtype(dtype).kind == "f" else None
            v = ds.createVariable(name, dtype, vdims, zlib=compress, fill_value=fill)
            v.setncatts({k: x for k, x in vattrs.items() if x is not None})
        self.set_attrs(attrs)
        self.n = 0

    def _truncate(self, n):
        """Keep the first n records of an existing .part file (for --resume)."""
        tmp = self.part.with_name(self.part.name + ".tmp")
        with netCDF4.Dataset(self.part) as src, netCDF4.Dataset(tmp, "w", format="NETCDF4") as dst:
            dst.setncatts({k: src.getncattr(k) for k in src.ncattrs()})
            for name, dim in src.dimensions.items():
                dst.createDimension(name, None if dim.isunlimited() else len(dim))
            for name, var in src.variables.items():
                fill = getattr(var, "_FillValue", None)
                out = dst.createVariable(name, var.dtype, var.dimensions, fill_value=fill)
                out.setncatts({k: var.getncattr(k) for k in var.ncattrs() if k != "_FillValue"})
                out[:] = var[:n] if var.dimensions and var.dimensions[0] == "time" else var[:]
        tmp.replace(self.part)

    def set_attrs(self, attrs):
        for k, v in attrs.items():
            self.ds.setncattr(k, v if not isinstance(v, bool) else int(v))

    def append(self, time, **values):
        k = self.n
        self.ds["time"][k] = time
        for name, arr in values.items():
            self.ds[name][k] = arr
        self.n += 1
        self.ds.sync()

    def close(self, complete: bool, attrs=None):
        if attrs:
            self.set_attrs(attrs)
        self.ds.close()
        if complete:
            finish(self.path)


def flags(meanings: dict, dtype) -> dict:
    """CF flag attributes of a code variable: flag_values and flag_meanings from {code: word}."""
    return {"flag_values": np.array(list(meanings), dtype), "flag_meanings": " ".join(meanings.values())}


class StateFileError(ValueError):
    """A file that cannot serve as a state: the message names it and what is wrong."""


STATE_VARS = ("pos", "vel", "rho", "p", "status", "kind", "mk", "idp", "mass")
OPTIONAL_VARS = ("zone", "serial")  # read when present: the open boundaries' per-snapshot arrays


def read_snapshot(path, time=None, extra=()):
    """One snapshot of a state.nc: (arrays by particle id, attrs, time [s]).

    time None takes the last record; otherwise the record nearest to it, which must lie within
    half the spacing of the records (or 1e-9 s for a single record). `extra` names more
    per-particle variables to read; their units are returned as arrays["units"][name]."""
    path = Path(path)
    if not path.is_file():
        raise StateFileError(f"{path}: no such file")
    try:
        ds = netCDF4.Dataset(path)
    except OSError as e:
        raise StateFileError(f"{path}: not a netCDF file ({e})") from None
    with ds:
        missing = [v for v in STATE_VARS if v not in ds.variables]
        if missing or "dim" not in ds.ncattrs():
            raise StateFileError(f"{path}: not an sphcore state (missing {', '.join(missing) or 'attribute dim'})")
        times = np.asarray(ds["time"][:], float)
        if times.size == 0:
            raise StateFileError(f"{path}: holds no snapshot")
        if time is None:
            k = times.size - 1
        else:
            k = int(np.argmin(abs(times - time)))
            tol = 0.5 * np.min(np.diff(times)) if times.size > 1 else 1e-9
            if abs(times[k] - time) > tol:
                raise StateFileError(f"{path}: no snapshot at t = {time:g} s (it holds {times.size} from {times[0]:g} to {times[-1]:g} s)")
        arrays = {"units": {}}
        for v in extra:
            if v not in ds.variables or "particle" not in ds[v].dimensions:
                have = sorted(n for n in ds.variables if "particle" in ds[n].dimensions)
                raise StateFileError(f"{path}: no per-particle variable {v!r} (it holds {', '.join(have)})")
        for v in (*STATE_VARS, *(o for o in OPTIONAL_VARS if o in ds.variables), *extra):
            var = ds[v]
            arrays[v] = np.asarray(var[k] if var.dimensions[0] == "time" else var[:])
            arrays["units"][v] = getattr(var, "units", "")
        attrs = {a: ds.getncattr(a) for a in ds.ncattrs()}
    return arrays, attrs, float(times[k])
