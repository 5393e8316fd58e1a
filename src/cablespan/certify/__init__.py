"""Certified workspaces: boxes of poses proven inside or outside, and a volume bracket.

* :mod:`.bounds` — the proven bound on how far a margin moves over a box (the proof);
* :mod:`.affine` — inside by a tension certificate over affine columns (per orientation cell);
* :mod:`.separate` — outside by a separating direction over affine columns;
* :mod:`.centring` — the certificate's starting tensions (compiled);
* :mod:`.margins` — the seam: criteria with a margin and a bound (closure, static, feasible);
* :mod:`.core` — :func:`certify`, branch and bound over the sweep box;
* :mod:`.store` — the certificate as an xarray Dataset / Zarr store.

``cablespan.certify`` is both this subpackage and the function of the API
(``cablespan.certify(robot, ...)``): once the subpackage is imported, Python binds its name in
the package to the module, so the module is made callable, calling :func:`certify`.
"""

import sys
import types

from .core import Certificate, certify
from .margins import CERTIFIABLE, Certifiable, register

__all__ = ["CERTIFIABLE", "Certifiable", "Certificate", "certify", "register"]


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        return certify(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
