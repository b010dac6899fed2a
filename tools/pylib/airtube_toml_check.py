"""Checks for the tools' TOML files (campaigns, fleets): every error names the file, the line
that set the key, the key and the problem, like the route files' errors."""
import math


class FileError(Exception):
    """A bad input file or option: the message says where and why (exit code 2)."""


def line_of(text, key):
    """The first line of the file that sets `key` (for the error message), or None."""
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if stripped.startswith(key + " ") or stripped.startswith(key + "="):
            return number
    return None


def fail(path, text, key, problem):
    line = line_of(text, key.split(".")[-1])
    where = f"{path}:{line}" if line else path
    raise FileError(f"{where}: key '{key}': {problem}")


def number(path, text, key, value, lower=None, upper=None):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        fail(path, text, key, f"must be a finite number, got {value!r}")
    if (lower is not None and value < lower) or (upper is not None and value > upper):
        fail(path, text, key, f"must be in [{lower}, {upper}], got {value}")
    return float(value)
