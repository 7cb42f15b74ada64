"""Tests of the trajectory dataset format (mushroom_loco.datasets) on analytic trajectories.

The synthetic trajectories have closed-form qvel, so the finite-difference check, the
resampling accuracy and the yaw rotation can all be compared with exact values.
"""

from __future__ import annotations

import json
import os
from types import SimpleNamespace

import numpy as np
import pytest

from mushroom_loco.datasets import (
    DatasetError,
    TrajectoryDataset,
    augment_yaw,
    concatenate,
    finite_difference_velocity,
    load_dataset,
    resample,
    rotate_yaw,
    save_dataset,
    split,
    to_state_actions,
    to_transitions,
    train_test_split,
    validate,
    velocity_consistency,
)
from mushroom_loco.datasets import io as dataset_io
from mushroom_loco.rotations import quat_multiply, quat_to_rotvec, wxyz_to_xyzw, xyzw_to_wxyz

LEGS = ("FR", "FL", "RR", "RL")
JOINT_NAMES = tuple(f"{leg}_{part}_joint" for leg in LEGS for part in ("hip", "thigh", "calf"))
ROBOT = SimpleNamespace(name="a1", joint_names=JOINT_NAMES, nq=7 + len(JOINT_NAMES), nv=6 + len(JOINT_NAMES))
GOAL_NAMES = ["cos_direction", "sin_direction", "speed"]
JOINT_FREQ = 1.3  # Hz of the joint sines
FOOT_OFFSETS = np.array([[0.18, -0.13, -0.3], [0.18, 0.13, -0.3], [-0.18, -0.13, -0.3], [-0.18, 0.13, -0.3]])


def quat_z(angle: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)], axis=-1)


def quat_x(angle: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(angle / 2), np.sin(angle / 2), 0 * angle, 0 * angle], axis=-1)


def analytic_trajectory(
    n: int, frequency: float, heading: float = 0.3, speed: float = 0.8, yaw_rate: float = 0.4, seed: int = 0
) -> dict[str, np.ndarray]:
    """Base moving at constant world velocity while yawing and rolling; joints as sines; exact qvel."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / frequency
    w_z, w_roll, w_j = 2 * np.pi * 1.5, 2 * np.pi * 0.8, 2 * np.pi * JOINT_FREQ
    p0 = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), 0.3])
    v = speed * np.array([np.cos(heading), np.sin(heading)])

    pos = np.empty((n, 3))
    pos[:, :2] = p0[:2] + np.outer(t, v)
    pos[:, 2] = p0[2] + 0.02 * np.sin(w_z * t)
    lin = np.empty((n, 3))
    lin[:, :2] = v
    lin[:, 2] = 0.02 * w_z * np.cos(w_z * t)

    yaw = rng.uniform(-np.pi, np.pi) + yaw_rate * t
    roll = 0.05 * np.sin(w_roll * t + 1.0)
    roll_dot = 0.05 * w_roll * np.cos(w_roll * t + 1.0)
    quat = quat_multiply(quat_z(yaw), quat_x(roll))
    # Body-frame angular velocity of q_z(yaw) ⊗ q_x(roll): R_x(roll)^T (0, 0, yaw') + (roll', 0, 0).
    ang = np.stack([roll_dot, np.sin(roll) * yaw_rate, np.cos(roll) * yaw_rate], axis=1)

    amp = rng.uniform(0.2, 0.6, 12)
    phase = rng.uniform(0, 2 * np.pi, 12)
    offset = rng.uniform(-0.5, 0.5, 12)
    joints = offset + amp * np.sin(w_j * t[:, None] + phase)
    joint_vel = amp * w_j * np.cos(w_j * t[:, None] + phase)

    feet = pos[:, None, :] + np.einsum("nij,fj->nfi", _rot_z(yaw), FOOT_OFFSETS)
    contacts = np.sin(w_j * t[:, None] + np.array([0.0, np.pi, np.pi, 0.0])) > 0
    return {
        "qpos": np.concatenate([pos, quat, joints], axis=1),
        "qvel": np.concatenate([lin, ang, joint_vel], axis=1),
        "actions": offset + amp * np.sin(w_j * t[:, None] + phase + 0.2),
        "goals": np.tile([np.cos(heading), np.sin(heading), speed], (n, 1)),
        "feet_pos": feet,
        "contacts": contacts,
    }


def _rot_z(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    z, o = np.zeros_like(angle), np.ones_like(angle)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def make_dataset(
    lengths: tuple[int, ...] = (250, 180, 301), frequency: float = 100.0, robot: str = "a1", **kwargs: float
) -> TrajectoryDataset:
    parts = [
        analytic_trajectory(n, frequency, heading=0.3 + 1.1 * i, yaw_rate=0.4 - 0.3 * i, seed=i, **kwargs)
        for i, n in enumerate(lengths)
    ]
    arrays = {key: np.concatenate([p[key] for p in parts], axis=0) for key in parts[0]}
    return TrajectoryDataset(
        split_points=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
        metadata={
            "format_version": 1,
            "robot": robot,
            "joint_names": list(JOINT_NAMES),
            "frequency": frequency,
            "source": "analytic test trajectories",
            "goal_names": list(GOAL_NAMES),
            "generator": {"seed": 0},
        },
        action_mode="position",
        **arrays,
    )


@pytest.fixture
def dataset() -> TrajectoryDataset:
    return make_dataset()


def assert_datasets_equal(a: TrajectoryDataset, b: TrajectoryDataset, exact: bool = True) -> None:
    assert a.present_fields() == b.present_fields()
    assert np.array_equal(a.split_points, b.split_points)
    assert a.action_mode == b.action_mode
    for name, arr in a.row_arrays().items():
        other = getattr(b, name)
        assert arr.shape == other.shape, name
        if exact or arr.dtype == np.bool_:
            assert np.array_equal(arr, other), name
        else:
            np.testing.assert_allclose(arr, other, rtol=0, atol=1e-12, err_msg=name)


# --- format and accessors ------------------------------------------------------------------------


def test_clean_dataset_is_valid_and_consistent(dataset: TrajectoryDataset) -> None:
    validate(dataset, robot=ROBOT, frequency=100.0)
    errors = velocity_consistency(dataset)
    # Midpoint rule on smooth data: errors are O((omega dt)^2), far below the 0.3 tolerance.
    assert max(errors.values()) < 1e-2, errors


def test_accessors(dataset: TrajectoryDataset) -> None:
    assert len(dataset) == 731
    assert dataset.n_trajectories == 3
    assert dataset.frequency == 100.0 and dataset.robot == "a1" and dataset.joint_names == JOINT_NAMES
    assert dataset.trajectory_slices() == [slice(0, 250), slice(250, 430), slice(430, 731)]
    assert np.flatnonzero(dataset.last).tolist() == [249, 429, 730]
    traj = dataset.trajectory(1)
    assert len(traj) == 180 and traj.n_trajectories == 1
    assert np.array_equal(traj.qpos, dataset.qpos[250:430])
    assert np.array_equal(dataset.trajectory(-1).qvel, dataset.qvel[430:])
    with pytest.raises(IndexError):
        dataset.trajectory(3)
    copy = dataset.copy()
    copy.qpos[0, 0] += 1.0
    copy.metadata["generator"]["seed"] = 5
    assert dataset.qpos[0, 0] != copy.qpos[0, 0] and dataset.metadata["generator"]["seed"] == 0


def test_quaternion_helpers() -> None:
    q = np.array([0.5, 0.5, -0.5, 0.5])
    assert np.array_equal(xyzw_to_wxyz(wxyz_to_xyzw(q)), q)
    assert wxyz_to_xyzw(q).tolist() == [0.5, -0.5, 0.5, 0.5]
    # q and -q give the same (short) rotation vector; tiny angles keep precision.
    small = np.array([np.cos(1e-10), np.sin(1e-10), 0.0, 0.0])
    np.testing.assert_allclose(quat_to_rotvec(-small), [2e-10, 0, 0], rtol=1e-9)
    np.testing.assert_allclose(quat_to_rotvec(quat_z(np.array(3.0))), [0, 0, 3.0], rtol=1e-12)


# --- save / load ---------------------------------------------------------------------------------


def test_round_trip_is_exact_and_atomic(dataset: TrajectoryDataset, tmp_path) -> None:
    path = tmp_path / "walk.npz"
    assert save_dataset(dataset, path) == path
    assert os.listdir(tmp_path) == ["walk.npz"]  # no temporary file left behind
    loaded = load_dataset(path, robot=ROBOT, frequency=100.0)
    assert_datasets_equal(dataset, loaded)
    assert loaded.metadata == dataset.metadata
    assert loaded.split_points.dtype == np.int64 and loaded.qpos.dtype == np.float64
    with np.load(path, allow_pickle=False) as raw:
        assert raw["metadata"].shape == () and json.loads(str(raw["metadata"]))["format_version"] == 1


def test_save_writes_exact_path_without_extra_suffix(dataset: TrajectoryDataset, tmp_path) -> None:
    path = save_dataset(dataset, tmp_path / "walk.data")
    assert os.listdir(tmp_path) == ["walk.data"]
    assert_datasets_equal(dataset, load_dataset(path))


def test_save_of_invalid_dataset_leaves_no_file(dataset: TrajectoryDataset, tmp_path) -> None:
    dataset.qvel[5, 7] = np.nan
    with pytest.raises(DatasetError) as err:
        save_dataset(dataset, tmp_path / "bad.npz")
    assert err.value.field == "qvel"
    assert os.listdir(tmp_path) == []


def test_failed_write_keeps_old_file(dataset: TrajectoryDataset, tmp_path, monkeypatch) -> None:
    path = save_dataset(dataset, tmp_path / "walk.npz")
    before = path.read_bytes()

    def broken_write(file, arrays):
        file.write(b"half a file")
        raise OSError("disk full")

    monkeypatch.setattr(dataset_io, "_write_npz", broken_write)
    with pytest.raises(OSError, match="disk full"):
        save_dataset(dataset.trajectory(0), path)
    assert os.listdir(tmp_path) == ["walk.npz"]
    assert path.read_bytes() == before


def test_same_dataset_gives_identical_bytes(dataset: TrajectoryDataset, tmp_path) -> None:
    first = save_dataset(dataset, tmp_path / "a.npz").read_bytes()
    second = save_dataset(dataset.copy(), tmp_path / "b.npz").read_bytes()
    assert first == second


def _write_npz(path, **arrays) -> None:
    with open(path, "wb") as f:
        np.savez(f, **arrays)


def _raw_arrays(ds: TrajectoryDataset) -> dict[str, np.ndarray]:
    return dict(
        qpos=ds.qpos, qvel=ds.qvel, split_points=ds.split_points, metadata=np.array(json.dumps(ds.metadata))
    )


def test_load_errors(dataset: TrajectoryDataset, tmp_path) -> None:
    with pytest.raises(FileNotFoundError, match="missing.npz"):
        load_dataset(tmp_path / "missing.npz")

    garbage = tmp_path / "garbage.npz"
    garbage.write_bytes(b"this is not a zip archive at all")
    with pytest.raises(DatasetError) as err:
        load_dataset(garbage)
    assert err.value.field == "file"

    truncated = tmp_path / "truncated.npz"
    save_dataset(dataset, truncated)
    truncated.write_bytes(truncated.read_bytes()[:2000])
    with pytest.raises(DatasetError) as err:
        load_dataset(truncated)
    assert err.value.field == "file"

    raw = _raw_arrays(dataset)
    for key in ("qvel", "metadata", "split_points"):
        _write_npz(tmp_path / "m.npz", **{k: v for k, v in raw.items() if k != key})
        with pytest.raises(DatasetError) as err:
            load_dataset(tmp_path / "m.npz")
        assert err.value.field == key

    _write_npz(tmp_path / "typo.npz", **raw, contact=dataset.contacts)
    with pytest.raises(DatasetError) as err:
        load_dataset(tmp_path / "typo.npz")
    assert err.value.field == "contact" and "typo" in str(err.value)

    # Object arrays would need pickle: refused, not executed.
    _write_npz(tmp_path / "pickle.npz", **raw, goals=np.array([{"a": 1}], dtype=object))
    with pytest.raises(DatasetError) as err:
        load_dataset(tmp_path / "pickle.npz")
    assert err.value.field == "goals"


def test_last_flags_are_converted_to_split_points(dataset: TrajectoryDataset, tmp_path) -> None:
    raw = _raw_arrays(dataset)
    del raw["split_points"]
    _write_npz(tmp_path / "last.npz", **raw, last=dataset.last)
    loaded = load_dataset(tmp_path / "last.npz")
    assert np.array_equal(loaded.split_points, dataset.split_points)
    assert loaded.split_points.dtype == np.int64

    bad_last = dataset.last.copy()
    bad_last[-1] = False
    _write_npz(tmp_path / "bad_last.npz", **raw, last=bad_last)
    with pytest.raises(DatasetError) as err:
        load_dataset(tmp_path / "bad_last.npz")
    assert err.value.field == "last"


# --- validation ----------------------------------------------------------------------------------


def _corrupt(ds: TrajectoryDataset, how: str) -> None:
    if how == "qpos_shape":
        ds.qpos = ds.qpos[:, :-1]
    elif how == "qvel_nan":
        ds.qvel[100, 9] = np.nan
    elif how == "qpos_inf":
        ds.qpos[3, 0] = np.inf
    elif how == "qpos_dtype":
        ds.qpos = ds.qpos.astype(np.float32)
    elif how == "split_not_increasing":
        ds.split_points = np.array([0, 250, 250, 731])
    elif how == "split_wrong_end":
        ds.split_points = np.array([0, 250, 700])
    elif how == "split_float":
        ds.split_points = np.array([0.0, 731.0])
    elif how == "quaternion":
        ds.qpos[10, 3:7] *= 1.01
    elif how == "metadata_missing":
        del ds.metadata["source"]
    elif how == "metadata_version":
        ds.metadata["format_version"] = 2
    elif how == "metadata_frequency":
        ds.metadata["frequency"] = -100.0
    elif how == "joint_count":
        ds.metadata["joint_names"] = list(JOINT_NAMES[:-1])
    elif how == "goals_rows":
        ds.goals = ds.goals[:-1]
    elif how == "contacts_dtype":
        ds.contacts = ds.contacts.astype(np.float64)
    elif how == "action_mode":
        ds.action_mode = "velocity"
    elif how == "goal_names":
        ds.metadata["goal_names"] = ["speed"]
    elif how == "metadata_json":
        ds.metadata["generator"] = {"seed": np.int64(3)}


@pytest.mark.parametrize(
    ("how", "field"),
    [
        ("qpos_shape", "qpos"),
        ("qvel_nan", "qvel"),
        ("qpos_inf", "qpos"),
        ("qpos_dtype", "qpos"),
        ("split_not_increasing", "split_points"),
        ("split_wrong_end", "split_points"),
        ("split_float", "split_points"),
        ("quaternion", "qpos"),
        ("metadata_missing", "metadata.source"),
        ("metadata_version", "metadata.format_version"),
        ("metadata_frequency", "metadata.frequency"),
        ("joint_count", "joint_names"),
        ("goals_rows", "goals"),
        ("contacts_dtype", "contacts"),
        ("action_mode", "action_mode"),
        ("goal_names", "metadata.goal_names"),
        ("metadata_json", "metadata"),
    ],
)
def test_validation_failures_name_the_field(dataset: TrajectoryDataset, how: str, field: str) -> None:
    _corrupt(dataset, how)
    with pytest.raises(DatasetError) as err:
        validate(dataset)
    assert err.value.field == field, str(err.value)
    assert isinstance(err.value, ValueError)


def test_validation_against_robot_and_frequency(dataset: TrajectoryDataset) -> None:
    validate(dataset, robot=ROBOT, frequency=100)

    with pytest.raises(DatasetError) as err:
        validate(dataset, frequency=500.0)
    assert err.value.field == "metadata.frequency" and "resample" in str(err.value)

    other_robot = SimpleNamespace(name="go1", joint_names=JOINT_NAMES, nq=19, nv=18)
    with pytest.raises(DatasetError) as err:
        validate(dataset, robot=other_robot)
    assert err.value.field == "metadata.robot"

    swapped = list(JOINT_NAMES)
    swapped[0], swapped[3] = swapped[3], swapped[0]
    reordered = SimpleNamespace(name="a1", joint_names=tuple(swapped), nq=19, nv=18)
    with pytest.raises(DatasetError) as err:
        validate(dataset, robot=reordered)
    assert err.value.field == "joint_names" and "FR_hip_joint" in str(err.value)

    dataset.metadata["joint_names"][5] = "FL_knee_joint"
    with pytest.raises(DatasetError) as err:
        validate(dataset, robot=ROBOT)
    assert err.value.field == "joint_names" and "FL_knee_joint" in str(err.value)


def test_validation_against_real_robot_spec(dataset: TrajectoryDataset) -> None:
    robots = pytest.importorskip("mushroom_loco.robots")
    if not hasattr(robots, "get_robot"):
        pytest.skip("mushroom_loco.robots.get_robot not available yet")
    a1 = robots.get_robot("a1")
    assert tuple(a1.joint_names) == JOINT_NAMES
    validate(dataset, robot=a1)


@pytest.mark.parametrize("corruption", ["frequency_doubled", "qvel_doubled", "angular_world_frame", "glued"])
def test_inconsistent_velocities_are_caught(dataset: TrajectoryDataset, corruption: str) -> None:
    if corruption == "frequency_doubled":
        dataset.metadata["frequency"] = 200.0
    elif corruption == "qvel_doubled":
        dataset.qvel *= 2.0
    elif corruption == "angular_world_frame":
        # Tilt the base strongly so that world and body frames differ, then store world-frame rates.
        tilt = quat_x(np.array(1.0))
        dataset.qpos[:, 3:7] = quat_multiply(dataset.qpos[:, 3:7], tilt)
        dataset.qvel[:, 3:6] = dataset.qvel[:, 3:6] @ _rot_x(-1.0).T  # now correct body frame
        validate(dataset)
        rot = np.stack([_quat_to_matrix(q) for q in dataset.qpos[:, 3:7]])
        dataset.qvel[:, 3:6] = np.einsum("nij,nj->ni", rot, dataset.qvel[:, 3:6])
    elif corruption == "glued":
        dataset.split_points = np.array([0, 430, 731])
    errors = velocity_consistency(dataset)
    assert max(errors.values()) > 0.3, errors
    with pytest.raises(DatasetError) as err:
        validate(dataset)
    assert err.value.field == "qvel"
    message = str(err.value)
    assert "frequency in metadata may be wrong" in message
    assert any(group in message for group in ("base linear", "base angular", "joints"))


def test_velocity_metric_values(dataset: TrajectoryDataset) -> None:
    clean = velocity_consistency(dataset)
    doubled_freq = dataset.replace(metadata={**dataset.metadata, "frequency": 200.0})
    doubled_qvel = dataset.replace(qvel=2.0 * dataset.qvel)
    # fd = 2 v  -> |2v - v| / |v| = 1;   v' = 2v -> |v - 2v| / |2v| = 0.5.
    for group in ("base linear", "base angular", "joints"):
        assert clean[group] < 1e-2
        assert velocity_consistency(doubled_freq)[group] == pytest.approx(1.0, abs=0.02)
        assert velocity_consistency(doubled_qvel)[group] == pytest.approx(0.5, abs=0.02)


def test_short_trajectories_skip_velocity_check(dataset: TrajectoryDataset) -> None:
    short = split(dataset, [0]).take_rows(np.array([0, 1, 2, 3, 4]), np.array([0, 2, 3, 5]))
    short.qvel[:] = 123.0  # nonsense, but every trajectory is shorter than 3 rows
    validate(short)
    short.split_points = np.array([0, 2, 5])
    with pytest.raises(DatasetError) as err:
        validate(short)
    assert err.value.field == "qvel"


def test_finite_differences_match_mujoco_free_joint_convention() -> None:
    """qvel of a tumbling free body from MuJoCo itself must pass the check (body-frame angular rates)."""
    mujoco = pytest.importorskip("mujoco")
    xml = """
    <mujoco><option timestep="0.002" gravity="0 0 0"/>
      <worldbody><body name="base"><freejoint/><geom type="box" size="0.3 0.1 0.05" mass="5"/>
        <body pos="0.3 0 0"><joint name="j" type="hinge" axis="0 1 0"/><geom type="capsule" size="0.02 0.1"/>
        </body></body></worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qvel[:] = [0.5, -0.2, 0.1, 2.0, 1.0, 3.0, 4.0]
    qpos, qvel = [], []
    for _ in range(400):
        qpos.append(data.qpos.copy())
        qvel.append(data.qvel.copy())
        mujoco.mj_step(model, data)
    ds = TrajectoryDataset(
        qpos=np.array(qpos),
        qvel=np.array(qvel),
        split_points=np.array([0, 400]),
        metadata={
            "format_version": 1,
            "robot": "box",
            "joint_names": ["j"],
            "frequency": 500.0,
            "source": "mj",
        },
    )
    validate(ds)
    assert max(velocity_consistency(ds).values()) < 0.05
    # Same data with world-frame angular velocity is rejected.
    rot = np.stack([_quat_to_matrix(q) for q in ds.qpos[:, 3:7]])
    world = ds.replace(qvel=ds.qvel.copy())
    world.qvel[:, 3:6] = np.einsum("nij,nj->ni", rot, ds.qvel[:, 3:6])
    with pytest.raises(DatasetError, match="base angular"):
        validate(world)


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _quat_to_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_finite_difference_velocity_of_analytic_trajectory() -> None:
    traj = analytic_trajectory(2001, 1000.0)
    fd = finite_difference_velocity(traj["qpos"], 1000.0)
    vmid = 0.5 * (traj["qvel"][:-1] + traj["qvel"][1:])
    np.testing.assert_allclose(fd, vmid, atol=1e-4)


# --- resampling ----------------------------------------------------------------------------------


def test_resample_round_trip_500_100_500() -> None:
    ds = make_dataset(lengths=(1501, 1001), frequency=500.0)  # 3 s and 2 s
    down = resample(ds, 100.0)
    assert down.frequency == 100.0
    assert down.trajectory_lengths().tolist() == [301, 201]
    assert down.metadata["resampled_from"] == [{"frequency": 500.0, "method": "cubic_spline"}]
    validate(down, robot=ROBOT, frequency=100.0)
    # Downsampled values equal the analytic trajectory at the kept instants.
    truth = analytic_trajectory(301, 100.0, heading=0.3, yaw_rate=0.4, seed=0)
    np.testing.assert_allclose(down.trajectory(0).qpos, truth["qpos"], atol=1e-9)

    back = resample(down, 500.0)
    assert back.frequency == 500.0 and len(back.metadata["resampled_from"]) == 2
    assert np.array_equal(back.split_points, ds.split_points)
    validate(back, robot=ROBOT, frequency=500.0)
    # Accuracy everywhere, including the trajectory ends.
    for name in ("qpos", "qvel", "actions", "goals", "feet_pos"):
        err = np.max(np.abs(getattr(back, name) - getattr(ds, name)))
        assert err < 1e-3, (name, err)
    assert np.max(np.abs(back.qpos - ds.qpos)) < 1e-4
    for q in (down.qpos[:, 3:7], back.qpos[:, 3:7]):
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    # Contacts follow the nearest sample: identical except at the few switching instants.
    assert np.mean(back.contacts == ds.contacts) > 0.98


def test_resample_upsampling_matches_analytic_values() -> None:
    ds = make_dataset(lengths=(201,), frequency=100.0)
    up = resample(ds, 1000.0)
    truth = analytic_trajectory(2001, 1000.0, heading=0.3, yaw_rate=0.4, seed=0)
    assert len(up) == 2001
    np.testing.assert_allclose(up.qpos, truth["qpos"], atol=1e-4)
    np.testing.assert_allclose(up.qvel, truth["qvel"], atol=5e-3)


def test_resample_keeps_only_times_within_duration() -> None:
    ds = make_dataset(lengths=(1503, 2), frequency=500.0)  # 3.004 s and 0.002 s
    down = resample(ds, 100.0)
    assert down.trajectory_lengths().tolist() == [301, 1]
    np.testing.assert_array_equal(down.qpos[-1], ds.qpos[-2])


# --- yaw augmentation ----------------------------------------------------------------------------


def test_rotate_yaw_inverse_and_validity(dataset: TrajectoryDataset) -> None:
    theta = 0.7
    rotated = rotate_yaw(dataset, theta)
    validate(rotated, robot=ROBOT)  # includes the finite-difference check
    assert velocity_consistency(rotated)["base linear"] < 1e-2
    back = rotate_yaw(rotated, -theta)
    assert_datasets_equal(dataset, back, exact=False)
    assert back.metadata["yaw_rotation"] == pytest.approx(0.0, abs=1e-15)

    # Height, body-frame angular velocity, joints and actions are unchanged.
    assert np.array_equal(rotated.qpos[:, 2], dataset.qpos[:, 2])
    assert np.array_equal(rotated.qvel[:, 3:], dataset.qvel[:, 3:])
    assert np.array_equal(rotated.qpos[:, 7:], dataset.qpos[:, 7:])
    assert np.array_equal(rotated.actions, dataset.actions)
    # The planar distance of every point to the origin is preserved, its angle advanced by theta.
    angle = np.arctan2(rotated.qpos[:, 1], rotated.qpos[:, 0]) - np.arctan2(
        dataset.qpos[:, 1], dataset.qpos[:, 0]
    )
    np.testing.assert_allclose(np.angle(np.exp(1j * (angle - theta))), 0.0, atol=1e-12)


def test_rotate_yaw_rotates_goal_direction(dataset: TrajectoryDataset) -> None:
    theta = 2.5
    rotated = rotate_yaw(dataset, theta)
    old = np.arctan2(dataset.goals[:, 1], dataset.goals[:, 0])
    new = np.arctan2(rotated.goals[:, 1], rotated.goals[:, 0])
    np.testing.assert_allclose(np.angle(np.exp(1j * (new - old - theta))), 0.0, atol=1e-12)
    assert np.array_equal(rotated.goals[:, 2], dataset.goals[:, 2])  # speed unchanged
    # The goal direction still matches the direction of the base velocity.
    heading = np.arctan2(rotated.qvel[:, 1], rotated.qvel[:, 0])
    np.testing.assert_allclose(np.angle(np.exp(1j * (new - heading))), 0.0, atol=1e-12)
    # Feet keep their position relative to the base, rotated with it.
    rel_old = np.linalg.norm(dataset.feet_pos - dataset.qpos[:, None, :3], axis=2)
    rel_new = np.linalg.norm(rotated.feet_pos - rotated.qpos[:, None, :3], axis=2)
    np.testing.assert_allclose(rel_new, rel_old, atol=1e-12)


def test_rotate_yaw_leaves_other_goals_alone(dataset: TrajectoryDataset) -> None:
    dataset.metadata["goal_names"] = ["vx", "vy", "speed"]
    rotated = rotate_yaw(dataset, 1.0)
    assert np.array_equal(rotated.goals, dataset.goals)


def test_augment_yaw(dataset: TrajectoryDataset) -> None:
    angles = [0.0, np.pi / 2, -2.0]
    aug = augment_yaw(dataset, angles)
    assert len(aug) == 3 * len(dataset) and aug.n_trajectories == 9
    assert aug.metadata["augmented_yaw_angles"] == angles
    validate(aug, robot=ROBOT)
    assert_datasets_equal(split(aug, [0, 1, 2]), dataset)
    expected = rotate_yaw(dataset, np.pi / 2)
    assert_datasets_equal(split(aug, [3, 4, 5]), expected)


# --- concatenate / split -------------------------------------------------------------------------


def test_concatenate_split_round_trip(dataset: TrajectoryDataset) -> None:
    parts = [split(dataset, [i]) for i in range(dataset.n_trajectories)]
    assert [len(p) for p in parts] == [250, 180, 301]
    joined = concatenate(parts)
    assert_datasets_equal(joined, dataset)
    assert joined.metadata == dataset.metadata
    reordered = split(dataset, [2, 0])
    assert reordered.trajectory_lengths().tolist() == [301, 250]
    assert np.array_equal(reordered.qpos[:301], dataset.qpos[430:])
    assert_datasets_equal(concatenate([split(dataset, [0, 1]), split(dataset, [2])]), dataset)


def test_train_test_split(dataset: TrajectoryDataset) -> None:
    big = concatenate([dataset, rotate_yaw(dataset, 1.0), rotate_yaw(dataset, 2.0)])
    train, test = train_test_split(big, test_fraction=0.3, seed=4)
    assert test.n_trajectories == 3 and train.n_trajectories == 6
    assert len(train) + len(test) == len(big)
    again_train, again_test = train_test_split(big, test_fraction=0.3, seed=4)
    assert_datasets_equal(test, again_test)
    # Whole trajectories: every test trajectory is one of the originals, row for row.
    originals = {big.trajectory(i).qpos.tobytes() for i in range(big.n_trajectories)}
    for part in (train, test):
        for i in range(part.n_trajectories):
            assert part.trajectory(i).qpos.tobytes() in originals


def test_concatenate_rejects_mismatches(dataset: TrajectoryDataset) -> None:
    other = make_dataset(robot="go1")
    with pytest.raises(DatasetError) as err:
        concatenate([dataset, other])
    assert err.value.field == "metadata.robot"

    with pytest.raises(DatasetError) as err:
        concatenate([dataset, make_dataset(frequency=50.0)])
    assert err.value.field == "metadata.frequency"

    with pytest.raises(DatasetError) as err:
        concatenate([dataset, dataset.replace(feet_pos=None)])
    assert err.value.field == "feet_pos"

    renamed = dataset.copy()
    renamed.metadata["joint_names"] = [n.replace("calf", "knee") for n in JOINT_NAMES]
    with pytest.raises(DatasetError) as err:
        concatenate([dataset, renamed])
    assert err.value.field == "joint_names"


# --- transitions ---------------------------------------------------------------------------------


def _obs_fn(qpos: np.ndarray, qvel: np.ndarray, goals: np.ndarray | None) -> np.ndarray:
    return np.concatenate([qpos[:, 2:], qvel, goals], axis=1)


def test_to_transitions_never_crosses_trajectories(dataset: TrajectoryDataset) -> None:
    calls = []

    def counting_obs_fn(qpos, qvel, goals):
        calls.append(len(qpos))
        return _obs_fn(qpos, qvel, goals)

    obs, next_obs = to_transitions(dataset, counting_obs_fn)
    assert calls == [len(dataset)]  # one call for all rows
    assert obs.shape == next_obs.shape == (len(dataset) - dataset.n_trajectories, 17 + 18 + 3)
    full = _obs_fn(dataset.qpos, dataset.qvel, dataset.goals)
    expected_rows = np.concatenate([np.arange(s.start, s.stop - 1) for s in dataset.trajectory_slices()])
    assert np.array_equal(obs, full[expected_rows])
    assert np.array_equal(next_obs, full[expected_rows + 1])
    # No pair starts on the last row of a trajectory.
    assert not np.any(np.isin(expected_rows, np.flatnonzero(dataset.last)))


def test_to_state_actions(dataset: TrajectoryDataset) -> None:
    obs, actions = to_state_actions(dataset, _obs_fn)
    assert obs.shape[0] == actions.shape[0] == len(dataset)
    assert np.array_equal(actions, dataset.actions)
    with pytest.raises(DatasetError) as err:
        to_state_actions(dataset.replace(actions=None, action_mode=None), _obs_fn)
    assert err.value.field == "actions"
