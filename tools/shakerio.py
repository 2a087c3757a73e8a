"""Read shaker's HDF5 output (results series, fields, profiles, checkpoints) into numpy.

Formats: docs/formats.md (what the models write) and docs/io.md (how src/io stores it).
Needs h5py and numpy (Debian's /usr/bin/python3).

    import shakerio
    s = shakerio.load_series("run.h5")          # {"cycle": array, "time": array, "psi2": ...}
    cfg = shakerio.load_config("run.h5")        # {"gamma": 2.2, "seed": 1, ...}
    z = shakerio.load_field("run.h5", "zcm", 400)   # 2-D array [ny, nx]
"""
import glob
import os
import re

import h5py
import numpy as np

__all__ = ["load_series", "load_config", "load_provenance", "load_summary", "list_fields",
           "load_field", "field_attrs", "load_profiles", "text"]


def text(value):
    """An HDF5 string attribute as str (variable-length strings come as str, fixed-length as bytes)."""
    if isinstance(value, np.ndarray) and value.shape in ((), (1,)):
        value = value.reshape(-1)[0] if value.shape else value[()]
    if isinstance(value, (bytes, np.bytes_)):
        return value.decode("utf-8", errors="replace")
    return str(value)


def _python(value):
    """An attribute as a plain Python value (str, bool, int, float or a numpy array)."""
    if isinstance(value, (bytes, np.bytes_, str)):
        return text(value)
    if isinstance(value, np.ndarray):
        return value if value.size != 1 or value.ndim > 0 else value[()]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _attrs(obj):
    return {k: _python(v) for k, v in obj.attrs.items()}


def load_series(path):
    """Every /series column as a 1-D float array, in the order the run first wrote them."""
    with h5py.File(path, "r") as f:
        if "series" not in f:
            return {}
        g = f["series"]
        order = [c for c in text(g.attrs.get("columns", "")).split(",") if c]
        order += sorted(c for c in g if c not in order)
        return {c: np.asarray(g[c][()], dtype=float) for c in order if c in g}


def load_config(path):
    """The resolved configuration of the run: parameter name -> value (typed)."""
    with h5py.File(path, "r") as f:
        return _attrs(f["config"]) if "config" in f else {}


def load_provenance(path):
    """model, code_version, command_line, ranks, host, date_utc, config_yaml (and restarts)."""
    with h5py.File(path, "r") as f:
        return _attrs(f["provenance"]) if "provenance" in f else {}


def finished_runs(root, prefix):
    """The finished runs of a scan directory: (path of results.h5, its summary) for every
    <root>/<prefix>-<number>/results.h5 whose /summary holds psi2_mean (unfinished runs have none),
    sorted by directory name."""
    out = []
    for d in sorted(glob.glob(os.path.join(root, prefix + "-*"))):
        path = os.path.join(d, "results.h5")
        if not re.search(prefix + r"-[0-9.]+$", d) or not os.path.exists(path):
            continue
        s = load_summary(path)
        if "psi2_mean" in s:
            out.append((path, s))
    return out


def load_summary(path):
    """/summary: its attributes (scalars, the text line) and its datasets (arrays)."""
    with h5py.File(path, "r") as f:
        if "summary" not in f:
            return {}
        g = f["summary"]
        out = _attrs(g)
        out.update({k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)})
        return out


def list_fields(path, name=None):
    """Indices of the stored fields: sorted list for `name`, else {name: indices} for all."""
    with h5py.File(path, "r") as f:
        if "fields" not in f:
            return [] if name is not None else {}
        g = f["fields"]
        groups = [n for n in g if isinstance(g[n], h5py.Group)]
        if name is not None:
            return sorted(int(k) for k in g[name]) if name in groups else []
        return {n: sorted(int(k) for k in g[n]) for n in groups}


def _field_path(name, index):
    return "fields/%s/%09d" % (name, int(index))


def load_field(path, name, index):
    """Field `name` at `index` (an int, or -1 for the last one) as an array: 2-D [ny, nx] or 3-D
    [nz, ny, nx] (vector fields have a last axis of 3), x fastest."""
    if index == -1:
        indices = list_fields(path, name)
        if not indices:
            raise KeyError("%s: no fields '%s'" % (path, name))
        index = indices[-1]
    with h5py.File(path, "r") as f:
        p = _field_path(name, index)
        if p not in f:
            raise KeyError("%s: no field %s" % (path, p))
        return f[p][()]


def field_attrs(path, name, index):
    """The attributes of one field (time, cycle or step, sample)."""
    with h5py.File(path, "r") as f:
        return _attrs(f[_field_path(name, index)])


def load_profiles(path):
    """/profiles (docs/formats.md): phase, z, density, temperature, velocity_z, zcm arrays and the
    attributes cycles, profile_dz."""
    with h5py.File(path, "r") as f:
        if "profiles" not in f:
            return {}
        g = f["profiles"]
        out = {k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)}
        out.update(_attrs(g))
        return out
