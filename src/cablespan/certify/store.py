"""A certificate as a small xarray Dataset, written as a Zarr store (``cablespan certify --out``).

Variables: ``boxes`` (box, bound, axis) — ``[lo, hi]`` (bound 0, 1) per position axis (the
``axes`` attribute names them), metres — and ``label``
(box): 0 outside, 1 undetermined, 2 inside (``flag_values`` / ``flag_meanings``). Attributes
say what was proven: the criterion, the robot (name, file, source hash), the bounds, the
orientations (one, or a box: the total workspace), the tolerance, the volume bracket and the
proof (``proof``: the statement, see :mod:`cablespan.certify.bounds`,
:mod:`cablespan.certify.affine`, :mod:`cablespan.certify.separate`).
"""

from __future__ import annotations

import json
import shutil
import warnings
from pathlib import Path

import numpy as np

from .core import LABELS, Certificate

__all__ = ["certificate_from_dataset", "to_dataset", "write_store"]

PROOF = (
    "every pose of an 'inside' box satisfies the criterion (strictly), no pose of an 'outside' "
    "box does; proven from the margin at the box centre and a bound on its motion over the box "
    "(cablespan.certify.bounds), or at each orientation cell by a tension certificate over "
    "affine columns (inside, cablespan.certify.affine) or a separating direction (outside, "
    "cablespan.certify.separate); the workspace volume within bounds lies in "
    "[volume_inside, volume_inside + volume_undetermined]"
)


def to_dataset(cert: Certificate, robot=None):
    """The certificate as an ``xarray.Dataset`` (module docstring)."""
    import xarray as xr

    boxes = np.concatenate([cert.outside, cert.undetermined, cert.inside])
    label = np.concatenate(
        [
            np.full(len(cert.outside), 0, np.int8),
            np.full(len(cert.undetermined), 1, np.int8),
            np.full(len(cert.inside), 2, np.int8),
        ]
    )
    attrs = {
        "kind": "certificate",
        "criterion": cert.criterion,
        "robot": cert.robot,
        "axes": json.dumps(list(cert.axes)),
        "bounds": json.dumps(cert.bounds.tolist()),
        "orientations": json.dumps(cert.orientations),
        "tol": cert.tol,
        "volume_inside": cert.volume_inside,
        "volume_undetermined": cert.volume_undetermined,
        "volume_outside": cert.volume_outside,
        "volume_units": cert.unit,
        "evaluations": cert.evaluations,
        "levels": cert.levels,
        "elapsed_s": cert.elapsed,
        "budget_spent": int(cert.budget_spent),
        "proof": PROOF,
    }
    if robot is not None:
        attrs["robot_file"] = str(robot.path) if getattr(robot, "path", None) else ""
        attrs["source_hash"] = getattr(robot, "source_hash", "")
    return xr.Dataset(
        {
            "boxes": (("box", "bound", "axis"), boxes, {"units": "m", "long_name": "box [lo, hi]"}),
            "label": (
                ("box",),
                label,
                {
                    "flag_values": [0, 1, 2],
                    "flag_meanings": " ".join(LABELS),
                    "long_name": "what the box was proven to be",
                },
            ),
        },
        attrs=attrs,
    )


def certificate_from_dataset(ds) -> Certificate:
    """The :class:`Certificate` of a dataset written by :func:`to_dataset`."""
    boxes = np.asarray(ds["boxes"].values, dtype=float)
    label = np.asarray(ds["label"].values)
    a = ds.attrs
    return Certificate(
        inside=boxes[label == 2],
        outside=boxes[label == 0],
        undetermined=boxes[label == 1],
        volume_inside=float(a["volume_inside"]),
        volume_undetermined=float(a["volume_undetermined"]),
        volume_outside=float(a["volume_outside"]),
        criterion=a["criterion"],
        robot=a["robot"],
        axes=tuple(json.loads(a["axes"])),
        bounds=np.asarray(json.loads(a["bounds"]), dtype=float),
        orientations=json.loads(a["orientations"]),
        tol=float(a["tol"]),
        evaluations=int(a["evaluations"]),
        levels=int(a["levels"]),
        elapsed=float(a["elapsed_s"]),
        budget_spent=bool(a["budget_spent"]),
    )


def write_store(cert: Certificate, path, robot=None) -> Path:
    """Write the certificate as a Zarr store at ``path``, whole or not at all (a temporary
    directory beside it, renamed). An existing store there is replaced."""
    from ..errors import OutputError

    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if tmp.exists():
            shutil.rmtree(tmp)
        with warnings.catch_warnings():  # consolidated metadata (as the results store): zarr
            warnings.simplefilter("ignore", category=UserWarning)  # says it is not in v3's spec
            to_dataset(cert, robot).to_zarr(tmp, mode="w", consolidated=True)
        if path.exists():
            shutil.rmtree(path) if path.is_dir() else path.unlink()
        tmp.rename(path)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputError(f"{path}: cannot write the store ({exc.strerror or exc})") from None
    return path
