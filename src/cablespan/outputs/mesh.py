"""Mesh export of the workspace's refined boundary: PLY, STL, OBJ through trimesh.

:func:`write_mesh` writes the triangle mesh of a :class:`cablespan.results.shape.WorkspaceShape`
(spatial robots) in the format of the file's extension; the mesh is oriented (normals out of the
region) and closed: watertight where the region stays inside the sweep box, closed by caps on the
box's faces where it reaches it (``WorkspaceShape.touches_box``). Registered as the ``mesh``
writer (``write("mesh", robot, ds, "out/ws.stl")``), which computes the shape with the defaults.
Needs the ``shape`` extra (``pip install 'cablespan[shape]'``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import ArgumentError, OutputError
from ..results.shape import WorkspaceShape, workspace_shape
from .registry import register_writer

__all__ = ["MESH_FORMATS", "write_mesh"]

#: File extensions :func:`write_mesh` writes.
MESH_FORMATS = (".ply", ".stl", ".obj")


def write_mesh(shape: WorkspaceShape, path: str | Path) -> Path:
    """Write the shape's triangle mesh to ``path`` (``.ply``, ``.stl`` or ``.obj``)."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in MESH_FORMATS:
        raise ArgumentError("mesh", f"{path}: expected a {', '.join(MESH_FORMATS)} file")
    if shape.mesh is None:
        raise ArgumentError(
            "mesh", f"{path}: a {shape.motion} workspace has no surface mesh (spatial robots only)"
        )
    try:
        import trimesh
    except ImportError:  # pragma: no cover - the extra is part of dev
        raise ArgumentError("mesh", "needs trimesh: pip install 'cablespan[shape]'") from None
    mesh = trimesh.Trimesh(shape.mesh.vertices, shape.mesh.faces, process=False)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        mesh.export(tmp, file_type=ext[1:])
        tmp.replace(path)  # never a half-written mesh under the final name
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"{path}: cannot be written ({exc.strerror or exc})") from None
    return path


def _write(robot: Any, ds: Any, path: str | Path, shape: WorkspaceShape | None = None, **opts):
    shape = shape if shape is not None else workspace_shape(ds, robot, **opts)
    return [write_mesh(shape, path)]


register_writer(
    "mesh",
    MESH_FORMATS,
    _write,
    description="triangle mesh of the refined workspace boundary (PLY, STL, OBJ; trimesh)",
)
