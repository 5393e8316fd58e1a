"""``cablespan check FILE --position X Y [Z]``: one pose against a criterion, with the evidence.

Wrench closure (default): the verdict, the n + 1 simplex-target distances and the cables. With
``--criterion feasible`` or ``static``: the verdict, the capacity margin and, for each required
wrench (gravity included), tensions within the limits that balance it — a certificate anyone can
check (``W t + w_e = 0``).

Every pose also gets its clearance (interference:
:func:`cablespan.criteria.interference.clearance_report`) and the closest pair.

Robots of very many cables are bounded, and say so. The verdict and the distances always come
(the cone distance: milliseconds, 2,000 cables included), but three parts grow fast with the
cable count m, measured on two cores with the console script's interpreted kernels:

* the closure margin and the capacity margin (feasible, static) shift a hyperplane over every
  (n − 1)-subset of the cables, C(m, n − 1) of them (0.4–1.2 ms each: C(20, 5) = 15,504 took 6 s,
  C(100, 5) = 7.5·10⁷ would take hours): above :data:`MAX_FACETS` the closure margin is left
  out with a warning, and ``--criterion feasible|static`` is refused (the capacity margin is its
  verdict);
* the tension factor (2.6 s for 100 point-mass cables, 30 s for 200): left out above
  :data:`MAX_TENSION_FACTOR_CABLES` cables;
* the clearance of every pair of elements, m (m − 1) / 2 pairs (1.75 s for 19,900): left out
  above :data:`MAX_CLEARANCE_PAIRS` pairs.
"""

from __future__ import annotations

import argparse
import json
import math
from types import SimpleNamespace

from ..errors import CablespanError
from .defaults import MAX_LENGTH
from .info import load_quietly

#: The most hyperplane-shifting facets, C(m, n − 1), of a margin ``check`` computes (module doc).
MAX_FACETS = 10**4
#: The most cables whose tension factor ``check`` computes.
MAX_TENSION_FACTOR_CABLES = 100
#: The most element pairs (cables, platform, obstacles) whose clearances ``check`` computes.
MAX_CLEARANCE_PAIRS = 50_000


def _facets(robot) -> int:
    """C(m, n − 1): the hyperplane-shifting facets of the robot's margins."""
    return math.comb(robot.m, robot.n - 1)


def _pairs(robot) -> int:
    """The element pairs of the clearance (each cable, the platform, each obstacle)."""
    from ..criteria.interference import element_names

    k = len(element_names(robot))
    return k * (k - 1) // 2


def add_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", metavar="FILE", help="robot config, e.g. robots/ipanema_1.toml")
    parser.add_argument(
        "--position",
        nargs="+",
        type=float,
        required=True,
        metavar="X",
        help="platform origin in the world frame, metres: X Y (planar) or X Y Z (spatial)",
    )
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--rpy-deg",
        nargs=3,
        type=float,
        metavar=("R", "P", "Y"),
        help="spatial orientation, roll-pitch-yaw in degrees (R = Rz(Y) Ry(P) Rx(R))",
    )
    group.add_argument("--theta-deg", type=float, metavar="T", help="planar orientation, degrees")
    parser.add_argument(
        "--criterion",
        metavar="NAME[,NAME...]",
        help="what the pose must satisfy, the names and comma lists of cablespan sweep: closure "
        "(wrench closure), feasible (tension limits, gravity, the file's [requirements]), static "
        "(tension limits and gravity), dynamic (every acceleration of the file's [requirements] "
        "box at its twist: the worst vertex combination and one tension vector for it), "
        "interference (no cable collides), or several joined by "
        "commas, holding together (e.g. closure,interference); the evidence shown is "
        "feasible's or static's if named, else closure's, with the clearance; default: the "
        "file's [sweep] criterion, else closure",
    )
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")


def run(args: argparse.Namespace) -> int:
    robot, notes = load_quietly(args.file)  # the file and the flags first, the kernels after
    import numpy as np

    from ..model.orientation import from_rpy

    planar = robot.motion in ("planar", "planar-point")
    d = 2 if planar else 3
    if len(args.position) != d:
        raise CablespanError(
            f"--position: expected {d} numbers for motion {robot.motion!r}, "
            f"got {len(args.position)}"
        )
    if not all(math.isfinite(x) for x in args.position):
        raise CablespanError(f"--position: expected finite numbers, got {args.position}")
    if any(abs(x) > MAX_LENGTH for x in args.position):
        raise CablespanError(
            f"--position: expected coordinates within ±{MAX_LENGTH:g} m, got {args.position}"
        )
    for flag, angles in (("--rpy-deg", args.rpy_deg), ("--theta-deg", args.theta_deg)):
        values = [] if angles is None else angles if isinstance(angles, list) else [angles]
        if not all(math.isfinite(v) for v in values):
            raise CablespanError(f"{flag}: expected finite numbers, got {values}")
    if args.rpy_deg is not None and robot.motion != "spatial":
        raise CablespanError(f"--rpy-deg: only for spatial robots, not motion {robot.motion!r}")
    if args.theta_deg is not None and robot.motion != "planar":
        raise CablespanError(f"--theta-deg: only for planar robots, not motion {robot.motion!r}")
    if args.rpy_deg is not None:
        orientation = from_rpy(*np.radians(args.rpy_deg))
    elif args.theta_deg is not None:
        orientation = math.radians(args.theta_deg)
    else:
        orientation = None
    P = np.asarray([args.position], dtype=float)
    from ..cone.closure import regular_simplex, simplex_inradius
    from ..criteria import WRENCH_CLOSURE
    from ..criteria.interference import clearance_report
    from ..model.structure import cable_vectors
    from .sweep import robot_criterion

    crit = robot_criterion(robot, args.criterion)  # as sweep takes it, the file's default too
    parts = getattr(crit, "parts", (crit,))
    feasibility = [p for p in parts if p.name in ("wrench_feasible", "static", "dynamic")]
    holds = None  # the whole criterion's verdict, where it is more than its evidence's
    if len(parts) > 1 or parts[0].name not in (
        "wrench_closure",
        "wrench_feasible",
        "static",
        "dynamic",
    ):
        holds = bool(np.asarray(crit.evaluate(robot, P, orientation)[crit.verdict.name])[0])
    if feasibility:
        return _feasibility(args, robot, notes, crit, feasibility[0], holds, P, orientation, d)
    values = WRENCH_CLOSURE.evaluate(robot, P, orientation, metric=True)
    evidence = WRENCH_CLOSURE
    res = SimpleNamespace(
        closure=values[evidence.verdict.name],
        valid=values[evidence.valid.name],
        distances=np.asarray(values[evidence.metric.name]),
        iterations=values["iterations"],
    )
    L, _ = cable_vectors(robot, P, orientation)
    lengths = np.linalg.norm(L[0], axis=1)
    directions = np.divide(
        L[0], lengths[:, None], out=np.zeros_like(L[0]), where=lengths[:, None] > 0
    )
    decision_margin = simplex_inradius(regular_simplex(robot.n))
    notes = list(notes)
    pairs = _pairs(robot)
    if pairs <= MAX_CLEARANCE_PAIRS:
        clear = clearance_report(robot, P[0], orientation)
    else:
        clear = {"clearance": math.nan, "free": None, "closest": None}
        notes.append(
            f"clearance not computed: {pairs} element pairs exceed the limit of "
            f"{MAX_CLEARANCE_PAIRS} of cablespan check"
        )
    tf, cm = _closure_quality(robot, P, orientation, notes)  # NaN unless closed
    out = _record(
        args,
        robot,
        crit,
        holds=bool(res.closure[0]) if holds is None else holds,
        closed=bool(res.closure[0]),
        valid=bool(res.valid[0]),
        distances=res.distances[0].tolist(),
        decision_margin=decision_margin,
        tension_factor=None if math.isnan(tf) else tf,
        closure_margin=None if math.isnan(cm) else cm,
        moment_length=float(robot.moment_length),
        iterations=int(res.iterations[0]),
        interference_free=clear["free"],
        clearance=clear["clearance"] if math.isfinite(clear["clearance"]) else None,
        closest_pair=clear["closest"],
        cables=[
            {"name": name, "length": float(length), "direction": u[:d].tolist()}
            for name, length, u in zip(robot.cable_names, lengths, directions, strict=True)
        ],
        warnings=notes,
    )
    if args.json:
        print(json.dumps(out))
        return 0
    print(_headline(args, robot, crit, out["holds"], out["valid"]))
    if holds is not None:
        print(f"  evidence of {evidence.title}: {'holds' if out['closed'] else 'does not hold'}")
    dist = ", ".join(f"{x:.3g}" for x in out["distances"])
    print(f"  distances to the {robot.n + 1} simplex targets: [{dist}]")
    print(
        f"  (closed iff all are 0; an open pose has one ≥ ρ = {decision_margin:.3g}, the "
        "decision margin)"
    )
    if robot.rigid:
        print(
            f"  (distances in the normalised wrench space: moments about the attachments' "
            f"centroid, divided by the moment length {robot.moment_length:.4g} m)"
        )
    if clear["closest"] is not None:
        what = "interference-free" if clear["free"] else "COLLIDING"
        print(
            f"  clearance {clear['clearance']:.4g} m between {clear['closest'][0]} and "
            f"{clear['closest'][1]}: {what}"
        )
    elif clear["free"] and clear["clearance"] == math.inf:
        print(
            "  clearance: no pair can collide (cables that share an end point meet only "
            "there, unless they run along each other): interference-free"
        )
    if out["tension_factor"] is not None:
        print(
            f"  tension factor {tf:.6g} (min t / max t of the most even internal tensions, "
            f"1 = all equal)"
        )
    if out["closure_margin"] is not None:
        print(
            f"  closure margin {cm:.6g} (largest ball of wrenches from tensions in [0, 1], "
            f"normalised wrench space)"
        )
    for c in out["cables"]:
        u = ", ".join(f"{x:+.4f}" for x in c["direction"])
        print(f"  {c['name']:<8} length {c['length']:.4f} m  direction ({u})")
    for w in notes:
        print(f"  warning: {w}")
    return 0


def _closure_quality(robot, P, orientation, notes: list[str]) -> tuple[float, float]:
    """Tension factor and closure margin (NaN unless closed), each left out with a note in
    ``notes`` beyond its limit (module docstring)."""
    from ..criteria.metrics import METRICS, metrics_of

    which = []
    if robot.m <= MAX_TENSION_FACTOR_CABLES:
        which.append("tension_factor")
    else:
        notes.append(
            f"tension factor not computed: {robot.m} cables exceed the limit of "
            f"{MAX_TENSION_FACTOR_CABLES} of cablespan check"
        )
    facets = _facets(robot)
    if facets <= MAX_FACETS:
        which.append("closure_margin")
    else:
        notes.append(
            f"closure margin not computed: C({robot.m}, {robot.n - 1}) = {facets:.3g} facets "
            f"exceed the limit of {MAX_FACETS:.0e} of cablespan check"
        )
    _, out = metrics_of(robot, P, orientation, tuple(k for k in METRICS if k in which))
    return (
        float(out["tension_factor"][0]) if "tension_factor" in out else math.nan,
        float(out["closure_margin"][0]) if "closure_margin" in out else math.nan,
    )


def _record(args, robot, crit, **fields) -> dict:
    """The ``--json`` record: the robot, the criterion (and ``holds``, when given), the pose as
    given on the command line, then the criterion's own ``fields``, in this order."""
    head = {"robot": robot.name, "motion": robot.motion, "criterion": crit.name}
    if "holds" in fields:
        head["holds"] = fields.pop("holds")
    pose = {"position": args.position, "rpy_deg": args.rpy_deg, "theta_deg": args.theta_deg}
    return head | pose | fields


def _headline(args, robot, crit, holds: bool, valid: bool) -> str:
    """``NAME at (x, y, z) rpy (…) deg: [NOT ]<criterion>``, with the invalid-pose reason."""
    pose = "(" + ", ".join(f"{x:g}" for x in args.position) + ")"
    if args.rpy_deg is not None:
        pose += " rpy " + "(" + ", ".join(f"{x:g}" for x in args.rpy_deg) + ") deg"
    if args.theta_deg is not None:
        pose += f" θ {args.theta_deg:g} deg"
    verdict = crit.title if holds else f"NOT {crit.title}"
    if not valid:
        verdict += " (invalid pose: a cable has zero length)"
    return f"{robot.name} at {pose}: {verdict}"


def _feasibility(args, robot, notes, crit, part, holds, P, orientation, d) -> int:
    """``--criterion feasible|static`` (``part``, alone or in the combination ``crit``, whose
    verdict is ``holds`` then): verdict, capacity margin, one tension vector a wrench."""
    import numpy as np

    from ..criteria import feasible as wf

    wf.require(part, robot)
    facets = _facets(robot)
    if facets > MAX_FACETS:
        raise CablespanError(
            f"{args.file}: --criterion {args.criterion or part.short_name}: the capacity margin of "
            f"{robot.m} cables shifts C({robot.m}, {robot.n - 1}) = {facets:.3g} hyperplanes, "
            f"beyond the limit of {MAX_FACETS:.0e} of cablespan check"
        )
    if part.name == "dynamic":
        return _dynamic(args, robot, notes, crit, P, orientation, d)
    static = part.name == "static"
    wrenches = np.zeros((1, robot.n)) if static else None
    res = wf.wrench_feasible(robot, P, orientation, wrenches, margin=True)
    pairs = wf.certificate(robot, P[0], orientation, wrenches)
    mass, _, g = wf.gravity_of(robot)
    out = _record(
        args,
        robot,
        crit,
        holds=bool(res.feasible[0]) if holds is None else holds,
        feasible=bool(res.feasible[0]),
        valid=bool(res.valid[0]),
        capacity_margin=float(res.capacity_margin[0]),
        moment_length=float(res.moment_length),
        mass=mass,
        gravity=g.tolist() if mass else None,
        tension_limits=robot.tension_limits.tolist(),
        wrenches=[
            {"external": we.tolist(), "tensions": None if t is None else t.tolist()}
            for we, t in pairs
        ],
        warnings=notes,
    )
    if args.json:
        print(json.dumps(out, allow_nan=True))
        return 0
    print(_headline(args, robot, crit, out["holds"], out["valid"]))
    if holds is not None:
        print(f"  evidence of {part.title}: {'holds' if out['feasible'] else 'does not hold'}")
    print(
        f"  capacity margin {out['capacity_margin']:.6g} N (≥ 0 iff it holds; moments about the "
        f"attachments' centroid, divided by {res.moment_length:.4g} m)"
    )
    if mass:
        print(f"  gravity: {mass:g} kg, g = ({', '.join(f'{x:g}' for x in g[:d])}) m/s²")
    k = len(pairs)
    print(f"  required external wrenches: {k}" + (" (gravity only)" if static else ""))
    shown = pairs if k <= 4 else pairs[:1]
    for we, t in shown:
        w = ", ".join(f"{x:.4g}" for x in we)
        if t is None:
            print(f"  w_e = ({w}): no tensions within the limits balance it")
            continue
        ts = ", ".join(f"{x:.4g}" for x in t)
        print(f"  w_e = ({w}): tensions ({ts}) N balance it (W t + w_e = 0)")
    if k > len(shown):
        print(f"  ({k - len(shown)} more required wrenches: see --json)")
    for w in notes:
        print(f"  warning: {w}")
    return 0


def _dynamic(args, robot, notes, crit, P, orientation, d) -> int:
    """``--criterion dynamic``: verdict, capacity margin, the worst vertex combination, its
    tensions."""
    from ..criteria.dynamic import dynamic_feasible, worst_combination

    res = dynamic_feasible(robot, P, orientation, margin=True)
    worst = worst_combination(robot, P[0], orientation)
    t = worst["tensions"]
    out = _record(
        args,
        robot,
        crit,
        feasible=bool(res.feasible[0]),
        valid=bool(res.valid[0]),
        capacity_margin=float(res.capacity_margin[0]),
        moment_length=float(res.moment_length),
        acceleration_box=None if res.box is None else res.box.tolist(),
        velocity=res.velocity.tolist(),
        combinations=worst["combinations"],
        worst={
            "acceleration": worst["acceleration"].tolist(),
            "wrench": worst["wrench"].tolist(),
            "capacity_margin": worst["capacity_margin"],
            "supply": worst["supply"].tolist(),
            "tensions": None if t is None else t.tolist(),
        },
        tension_limits=robot.tension_limits.tolist(),
        warnings=notes,
    )
    if args.json:
        print(json.dumps(out, allow_nan=True))
        return 0

    def vec(x):
        return "(" + ", ".join(f"{v:.4g}" for v in x) + ")"

    print(_headline(args, robot, crit, out["feasible"], out["valid"]))
    print(
        f"  capacity margin {out['capacity_margin']:.6g} N (≥ 0 iff it holds; the smallest of "
        f"{worst['combinations']} vertex combinations; moments divided by "
        f"{res.moment_length:.4g} m)"
    )
    box = "the given vertices" if res.box is None else f"box ±{vec(res.box)}"
    print(f"  accelerations (m/s², rad/s²): {box}; twist (m/s, rad/s) {vec(res.velocity)}")
    print(
        f"  worst combination: acceleration {vec(worst['acceleration'])}, external wrench "
        f"{vec(worst['wrench'])}, capacity margin {worst['capacity_margin']:.6g} N"
    )
    if t is None:
        print(f"  W t = {vec(worst['supply'])}: no tensions within the limits supply it")
    else:
        print(f"  W t = {vec(worst['supply'])}: tensions {vec(t)} N supply it")
    for w in notes:
        print(f"  warning: {w}")
    return 0
