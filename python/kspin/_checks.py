"""Argument checks shared by kspin's modules: the types and shapes that Python sees; the values
(ranges, NaN, ids) are checked by the C++ library, whose ValueError names the field."""

import numbers
import operator

import numpy as np


def real_array(value, name, ndim=None):
    """`value` as a float64 numpy array; TypeError unless it holds real numbers (bool, integer or
    floating), ValueError when its number of dimensions is not `ndim` (an int or a tuple)."""
    array = np.asarray(value)
    if array.dtype.kind not in "biuf":
        raise TypeError(f"{name} must hold real numbers, got dtype {array.dtype}")
    if ndim is not None:
        allowed = (ndim,) if isinstance(ndim, int) else tuple(ndim)
        if array.ndim not in allowed:
            wanted = " or ".join(f"{d}-D" for d in allowed)
            raise ValueError(f"{name} must be {wanted}, got shape {array.shape}")
    return array.astype(np.float64, copy=False)


def id_array(value, name):
    """`value` as an int64 numpy array of ids; TypeError unless they are integers (or floats
    that hold integers)."""
    array = np.asarray(value)
    if array.dtype.kind == "f":
        if not np.all(np.isfinite(array)) or not np.all(array == np.round(array)):
            raise ValueError(f"{name} must hold integer ids")
    elif array.dtype.kind not in "iu":
        raise TypeError(f"{name} must hold integer ids, got dtype {array.dtype}")
    return array.astype(np.int64)


def integer(value, name, low=None, high=None):
    """`value` as a Python int (TypeError for a float or a bool), in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    value = operator.index(value)
    if low is not None and value < low:
        raise ValueError(f"{name} must be >= {low}, got {value}")
    if high is not None and value > high:
        raise ValueError(f"{name} must be <= {high}, got {value}")
    return value


def real(value, name):
    """`value` as a float; TypeError unless it is a real number (NaN is left to the library)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    return float(value)


def choice(value, name, choices):
    """`value` if it is one of the strings `choices`: TypeError for a non-string, ValueError
    naming the choices otherwise."""
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a string, got {type(value).__name__}")
    if value not in choices:
        raise ValueError(f"{name} must be one of {', '.join(repr(c) for c in choices)}, got {value!r}")
    return value


def search_budget(time_limit, seed, threads, trials=None):
    """The budget arguments of a search, as the library takes them: (time_limit, trial_limit,
    threads, seed); trials None means no trial limit (0)."""
    trial_limit = 0 if trials is None else integer(trials, "trials", 1, 2**63 - 1)
    return real(time_limit, "time_limit"), trial_limit, integer(threads, "threads"), integer(seed, "seed", 0, 2**64 - 1)
