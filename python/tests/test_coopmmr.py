"""The Python module as a user calls it (run by ctest as python.pytest)."""

import os
import pathlib

import numpy as np
import pytest

import coopmmr

SOURCE = pathlib.Path(os.environ.get("COOPMMR_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENARIOS = SOURCE / "scenarios"
SHORT_HOP = SOURCE / "tests" / "data" / "short_hop.yaml"


def test_plan_returns_numpy_path_and_regions_that_hold_it():
    s = coopmmr.Scenario.from_file(SCENARIOS / "paper_sim.yaml")
    assert s.num_robots == 5
    p = coopmmr.plan(s)
    assert p.ok and p.status == "solved"
    assert isinstance(p.path, np.ndarray) and p.path.shape[1] == 2 and len(p.path) >= 2
    assert len(p.regions) == len(p.path) - 1
    for i, r in enumerate(p.regions):
        assert r.A.shape == (len(r.b), 2) and r.vertices.shape == (len(r.b), 2)
        # each region holds its own segment's ends: A x <= b
        for end in (p.path[r.segment], p.path[r.segment + 1]):
            assert np.all(r.A @ end <= r.b + 1e-7), (i, end)
        # and its vertices, counter-clockwise (positive area)
        x, y = r.vertices[:, 0], r.vertices[:, 1]
        assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0
    assert p.dilation_radius > 0.3
    assert p.reference.control_points.shape[1] == 2
    assert np.allclose(p.reference.samples[0], p.path[0], atol=1e-9)
    assert np.allclose(p.reference.samples[-1], p.path[-1], atol=1e-9)
    assert set(p.timing) == {"path", "regions", "reference"}


def short_hop_dict():
    """tests/data/short_hop.yaml as a dict, written out by hand."""
    return {
        "name": "short_hop_dict",
        "workspace": [[0.0, 0.0], [4.0, 3.0]],
        "static_obstacles": [[[2.0, 0.0], [2.4, 0.0], [2.4, 0.7], [2.0, 0.7]]],
        "dynamic_obstacles": [{"name": "walker", "radius": 0.15,
                               "waypoints": [[0.0, 3.5, 2.6], [4.0, 3.5, 2.6], [14.0, 3.5, 0.4], [40.0, 3.5, 0.4]]}],
        "object": {"footprint": np.array([[-0.35, -0.08], [0.35, -0.08], [0.35, 0.08], [-0.35, 0.08]]),
                   "start": [0.9, 1.5, 0.20, 0.0], "goal": [2.4, 1.7, 0.20, 0.0]},
        "robot": {
            "base": {"model": "differential_drive", "length": 0.28, "width": 0.22},
            "arm": {"mount": [0.08, 0.0, 0.12],
                    "dh": [[0.070, 0.000, 1.5707963267948966, 0.0], [0.000, 0.100, 0.0, 0.0],
                           [0.000, 0.125, 0.0, 0.0], [0.000, 0.000, 1.5707963267948966, 1.5707963267948966],
                           [0.120, 0.000, 0.0, 0.0]],
                    "joint_limits": [[-2.6, 2.6], [-1.4, 1.4], [-2.2, 2.2], [-2.0, 2.0], [-2.6, 2.6]]},
            "limits": {"v": [-0.3, 0.3], "omega": [-0.8, 0.8], "joint_velocity": [-0.6, 0.6]},
            "collision": {"base_radius": 0.18, "arm_radius": 0.10},
        },
        "robots": [{"grasp": {"position": [0.35, 0.0, 0.0], "yaw": 3.141592653589793}},
                   {"grasp": {"position": [-0.35, 0.0, 0.0], "yaw": 0.0}}],
        "planner": {"v_op": 0.2, "horizon": 3.0, "execute": 1.0, "dt": 0.25, "d_safe": 0.05, "d_safe_dyn": 0.10,
                    "goal_tolerance": 0.05, "max_time": 40.0,
                    "weights": {"control": [0.05, 0.25, 2.5, 2.5, 2.5, 5.0, 2.5], "tracking": [0.01, 0.01],
                                "terminal": 1.0e5}},
    }


def test_from_dict_plans_the_same_as_the_file():
    from_dict = coopmmr.plan(coopmmr.Scenario.from_dict(short_hop_dict()))
    from_file = coopmmr.plan(coopmmr.Scenario.from_file(SHORT_HOP))
    assert np.array_equal(from_dict.path, from_file.path)
    assert len(from_dict.regions) == len(from_file.regions)
    for a, b in zip(from_dict.regions, from_file.regions):
        assert np.array_equal(a.A, b.A) and np.array_equal(a.b, b.b)


def test_from_dict_errors_name_the_field():
    d = short_hop_dict()
    d["planner"]["dt"] = -1
    with pytest.raises(coopmmr.ScenarioError, match=r"<dict>:\d+: planner\.dt: .*> 0"):
        coopmmr.Scenario.from_dict(d)
    d = short_hop_dict()
    del d["robots"]
    with pytest.raises(coopmmr.ScenarioError, match="robots"):
        coopmmr.Scenario.from_dict(d)


def test_invalid_input_raises_with_the_clis_message(tmp_path):
    text = (SCENARIOS / "paper_sim.yaml").read_text().replace("v_op: 0.15", "v_op: fast")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    with pytest.raises(coopmmr.ScenarioError) as info:
        coopmmr.Scenario.from_file(bad)
    message = str(info.value)
    assert message.startswith("invalid scenario: " + str(bad) + ":")
    assert "planner.v_op" in message and "must be a number" in message
    assert isinstance(info.value, ValueError)
    with pytest.raises(coopmmr.ScenarioError, match="cannot read|cannot open|no such"):
        coopmmr.Scenario.from_file(tmp_path / "missing.yaml")


def test_walled_off_goal_is_a_plan_without_solution():
    d = short_hop_dict()
    d["workspace"] = [[0.0, 0.0], [7.0, 3.0]]
    d["object"]["goal"] = [5.5, 1.5, 0.2, 0.0]
    d["static_obstacles"].append([[3.4, 0.0], [3.6, 0.0], [3.6, 3.0], [3.4, 3.0]])  # a wall across the room
    p = coopmmr.plan(coopmmr.Scenario.from_dict(d))
    assert not p.ok
    assert p.status == "no_path" and p.reason


def test_run_reports_progress_and_returns_the_trajectory_and_summary():
    s = coopmmr.Scenario.from_file(SHORT_HOP)
    seen = []
    r = coopmmr.run(s, progress=lambda k, t, solve, status: seen.append((k, t, solve, status)), solve_time_cap=60)
    assert r.reached, r.reason
    assert r.summary["status"] == "reached" and r.summary["verified"]
    assert [k for k, *_ in seen] == list(range(1, len(seen) + 1))
    assert len(seen) == len(r.summary["horizons"])
    t = r.trajectory
    assert isinstance(t, np.ndarray) and t.shape == (len(t), len(t.columns))
    assert t.columns[:5] == ["t", "obj_x", "obj_y", "obj_z", "obj_yaw"] and "r2_dq5" in t.columns
    assert np.allclose(np.diff(t["t"]), 0.25)
    assert abs(t["obj_x"][-1] - 2.4) < 0.06 and abs(t["obj_y"][-1] - 1.7) < 0.06
    assert np.all(np.isfinite(np.asarray(t)))
    assert r.summary["time_to_goal"] == pytest.approx(t["t"][-1])


def test_import_map_covers_the_depot_and_plans(tmp_path):
    maps = SCENARIOS / "maps"
    out = tmp_path / "depot.yaml"
    s = coopmmr.import_map(maps / "depot.yaml", SCENARIOS / "compare.yaml",
                           start=(3.0, 4.0), goal=(12.0, 4.2), out=out)
    assert s.import_stats["blocked_cells"] == 5947
    assert s.import_stats["free_area_lost"] < 0.03
    assert out.exists() and "static_obstacles" in out.read_text()
    assert coopmmr.plan(s).ok
    with pytest.raises(coopmmr.ScenarioError, match="start"):
        coopmmr.import_map(maps / "depot.yaml", SCENARIOS / "compare.yaml",
                           start=(7.6, 4.0), goal=(12.0, 4.2))
