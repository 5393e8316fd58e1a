"""The platform's dynamics: the wrench a motion needs, from the pinocchio model's inertia.

:mod:`.newton_euler` gives, for a batch of poses with their accelerations and twists, the wrench
that the platform's motion needs (:func:`inertial_wrenches`), the gravity wrench
(:func:`gravity_wrenches`) and what the cables must therefore supply
(:func:`cable_wrenches`, ``W t = [f ; τ_O] − w_g − w``). Every criterion or tool that needs
motion (the dynamic-feasible workspace, tension distribution along a trajectory) takes its
required wrenches from here.
"""

from .newton_euler import *  # noqa: F403 (the package exports its one module's names)
from .newton_euler import __all__ as __all__
