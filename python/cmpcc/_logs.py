"""The run folder's CSV logs as dicts of numpy arrays (one parser for flown and loaded runs)."""

import io

import numpy as np


def parse_csv(text):
    """A CSV with a header row as {column: (n,) float array}.

    The logs are written with the shortest round-trip text of every double, so the arrays are the
    C++ values bit for bit.
    """
    header, _, body = text.partition("\n")
    names = header.strip().split(",")
    if not body.strip():
        return {name: np.zeros(0) for name in names}
    table = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2, dtype=np.float64)
    if table.shape[1] != len(names):
        raise ValueError(f"{len(names)} columns in the header, {table.shape[1]} in the rows")
    return {name: table[:, k].copy() for k, name in enumerate(names)}
