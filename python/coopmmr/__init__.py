"""coopmmr: cooperative transport by several mobile manipulators.

    import coopmmr
    s = coopmmr.Scenario.from_file("scenarios/compare.yaml")
    p = coopmmr.plan(s)                     # offline stage
    p.path, p.regions[0].A, p.regions[0].b  # numpy arrays
    r = coopmmr.run(s, progress=lambda k, t, solve, status: print(k, t))
    r.trajectory[:, r.trajectory.columns.index("obj_x")]
    r.summary["status"]

Invalid input raises coopmmr.ScenarioError (a ValueError) with the same
message as the command line: file, field path and line.
"""

import json
import os

import numpy as np

from . import _coopmmr
from ._coopmmr import ScenarioError

__all__ = ["Scenario", "Plan", "Reference", "Trajectory", "RunResult", "ScenarioError", "plan", "run", "import_map"]


class Scenario:
    """A validated scenario (the contract's YAML format)."""

    def __init__(self, native):
        self._native = native

    @classmethod
    def from_file(cls, path):
        """Loads a scenario YAML file. Raises ScenarioError for invalid input."""
        return cls(_coopmmr.Scenario.from_file(os.fspath(path)))

    @classmethod
    def from_dict(cls, data, source="<dict>"):
        """Builds a scenario from a dict with the YAML file's structure (lists or numpy arrays for points)."""
        def plain(value):
            if isinstance(value, np.ndarray):
                return value.tolist()
            if isinstance(value, np.generic):
                return value.item()
            raise TypeError(f"cannot put {type(value).__name__} in a scenario")
        return cls(_coopmmr.Scenario.from_text(json.dumps(data, default=plain), source))

    @classmethod
    def from_yaml(cls, text, source="<text>"):
        """Parses scenario YAML text; `source` names it in error messages."""
        return cls(_coopmmr.Scenario.from_text(text, source))

    @property
    def name(self):
        return self._native.name

    @property
    def num_robots(self):
        return self._native.num_robots

    def __repr__(self):
        return repr(self._native)


class Reference:
    """The quadratic-Bezier reference of the object's centre, timed at v_op."""

    def __init__(self, native_plan):
        self.control_points = native_plan.reference_control_points  # K x 2
        self.samples = native_plan.reference_samples                # one point per dt, M x 2
        self.duration = native_plan.reference_duration              # s


class Plan:
    """The offline stage's result: `path` (N x 2), `regions` (each with `A`, `b`, `vertices`,
    `segment`; A x <= b), `reference`, `dilation_radius`, `formation_radius`, `ok`, `status`, `reason`."""

    def __init__(self, native):
        self._native = native
        self.ok = native.ok
        self.status = native.status
        self.reason = native.reason
        self.path = native.path
        self.path_length = native.path_length
        self.regions = native.regions
        self.reference = Reference(native)
        self.dilation_radius = native.dilation_radius
        self.formation_radius = native.formation_radius
        self.timing = native.timing

    def __repr__(self):
        return f"<coopmmr.Plan {self.status}: {len(self.path)} path points, {len(self.regions)} regions>"


class Trajectory(np.ndarray):
    """trajectory.csv as a numpy array; `columns` names its columns, and
    `trajectory["obj_x"]` picks one by name."""

    def __new__(cls, values, columns):
        obj = np.asarray(values, dtype=float).view(cls)
        obj.columns = list(columns)
        return obj

    def __array_finalize__(self, obj):
        self.columns = getattr(obj, "columns", None)

    def __getitem__(self, key):
        if isinstance(key, str):
            return np.asarray(self)[:, self.columns.index(key)]
        return super().__getitem__(key)


class RunResult:
    """A closed-loop run: `trajectory` (Trajectory), `summary` (summary.json as a dict), `reached`, `reason`, `plan`."""

    def __init__(self, raw, plan):
        self.trajectory = Trajectory(raw.trajectory, raw.columns)
        self.summary = json.loads(raw.summary_json)
        self.reached = raw.reached
        self.reason = raw.reason
        self.plan = plan

    def __repr__(self):
        return f"<coopmmr.RunResult {self.summary['status']}: {len(self.trajectory)} rows>"


def _native(scenario):
    if not isinstance(scenario, Scenario):
        raise TypeError("expected a coopmmr.Scenario (Scenario.from_file or Scenario.from_dict)")
    return scenario._native


def _planned(native):
    p = _coopmmr.plan(native)
    if p.status == "invalid_problem":  # sizes the planner refuses: invalid input, as on the command line
        raise ScenarioError(f"invalid scenario: {native.source}: planner: {p.reason}")
    return Plan(p)


def import_map(map_yaml, template, start, goal, unknown="obstacle", tolerance=None, out=None):
    """A scenario from a ROS map_server map (image + YAML), as `coopmmr import-map` makes it.

    Every non-free cell (unknown ones too unless unknown="free") is covered by simple
    polygons that reach at most `tolerance` metres (default: one cell) beyond the cells;
    the workspace is the map's extent; robots, object, planner and dynamic obstacles come
    from `template` (a scenario file); the object's start and goal x, y from `start` and
    `goal`. With `out`, the scenario is also written there. The result's `import_stats`
    holds cell counts, polygons, vertices and the share of free area lost.
    Raises ScenarioError (a ValueError) for a bad map, template, start or goal.
    """
    if unknown not in ("obstacle", "free"):
        raise ValueError(f"unknown must be 'obstacle' or 'free', not {unknown!r}")
    template = os.fspath(template)
    with open(template, encoding="utf-8") as f:
        text = f.read()
    native, yaml_text, stats = _coopmmr.import_map(
        os.fspath(map_yaml), text, template, np.asarray(start, dtype=float), np.asarray(goal, dtype=float),
        unknown == "free", -1.0 if tolerance is None else float(tolerance), "" if out is None else os.fspath(out))
    if out is not None:
        with open(out, "w", encoding="utf-8") as f:
            f.write(yaml_text)
    scenario = Scenario(native)
    scenario.import_stats = stats
    scenario.yaml = yaml_text
    return scenario


def plan(scenario):
    """Runs the offline stage. Raises ScenarioError for a grasp no arm posture holds
    or a problem too large to plan; a problem without solution returns with ok False."""
    return _planned(_native(scenario))


def run(scenario, progress=None, solve_time_cap=0.0, plan=None):
    """Plans (unless `plan` is given) and runs the closed loop to the goal.

    progress: called after every horizon as progress(horizon, t, solve_time_s, status).
    solve_time_cap: CPU seconds per solve; 0 keeps the scenario's (0.9 T_e, 30 s from rest).
    A run that does not reach the goal returns with reached False and the reason."""
    native = _native(scenario)
    planned = plan if plan is not None else _planned(native)
    return RunResult(_coopmmr.run(native, planned._native, progress, solve_time_cap), planned)
