"""Physical checks of a kinematic reference, each returning numbers.

- ZMP: inverse dynamics (``mj_inverse``, contacts and constraints off) gives the wrench the ground
  must supply at the free joint; its zero-moment point on z = 0 is compared with the support
  polygon (convex hull of the sole capsules' end points of the feet in contact).
- Foot slide: horizontal drift and speed of each sole site while its foot is in contact.
- Self-collision: smallest signed distance (``mj_geomDistance``) between robot geoms of bodies
  that are neither parent and child nor excluded in the MJCF's <contact>.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

from mushroom_loco.datasets import TrajectoryDataset
from mushroom_loco.datasets.validation import finite_difference_velocity
from mushroom_loco.robots.g1.spec import G1, SIDES

SOLE_GEOMS = tuple((f"{s}_foot", f"{s}_foot_inner") for s in SIDES)
FOOT_SITES = tuple(f"{s}_foot_site" for s in SIDES)


@lru_cache(maxsize=1)
def g1_model() -> mujoco.MjModel:
    """The G1 MJCF as shipped (robot geoms collide only with the floor)."""
    return mujoco.MjModel.from_xml_path(str(G1.mjcf_path))


def _inverse_model() -> mujoco.MjModel:
    model = mujoco.MjModel.from_xml_path(str(G1.mjcf_path))
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    return model


def derivatives(qpos: np.ndarray, frequency: float) -> tuple[np.ndarray, np.ndarray]:
    """qvel and qacc (MuJoCo convention) by central first and second differences of one trajectory."""
    steps = finite_difference_velocity(qpos, frequency)
    qvel = np.empty((len(qpos), steps.shape[1]))
    qvel[1:-1] = 0.5 * (steps[:-1] + steps[1:])
    qvel[0], qvel[-1] = steps[0], steps[-1]
    qacc = np.empty_like(qvel)
    qacc[1:-1] = (steps[1:] - steps[:-1]) * frequency
    qacc[0], qacc[-1] = qacc[1], qacc[-2]
    return qvel, qacc


def multibody_zmp(qpos: np.ndarray, qvel: np.ndarray, qacc: np.ndarray) -> np.ndarray:
    """ZMP (T, 2) on the ground plane z = 0 of the full multibody motion."""
    model = _inverse_model()
    data = mujoco.MjData(model)
    out = np.empty((len(qpos), 2))
    for t in range(len(qpos)):
        data.qpos[:], data.qvel[:], data.qacc[:] = qpos[t], qvel[t], qacc[t]
        mujoco.mj_inverse(model, data)
        force = data.qfrc_inverse[:3]
        # Free-joint rotational forces are torques in the pelvis frame about the pelvis origin.
        torque = data.xmat[1].reshape(3, 3) @ data.qfrc_inverse[3:6]
        p = data.qpos[:3]
        out[t, 0] = p[0] - (torque[1] + p[2] * force[0]) / force[2]
        out[t, 1] = p[1] - (p[2] * force[1] - torque[0]) / force[2]
    return out


def sole_points(model: mujoco.MjModel, data: mujoco.MjData, foot: int) -> np.ndarray:
    """End points (4, 2) of the two sole capsules' axes of one foot (0 left, 1 right), on the ground."""
    points = []
    for name in SOLE_GEOMS[foot]:
        g = model.geom(name).id
        axis = data.geom_xmat[g].reshape(3, 3)[:, 2] * model.geom_size[g, 1]
        points += [data.geom_xpos[g] + axis, data.geom_xpos[g] - axis]
    return np.array(points)[:, :2]


def polygon_distance(point: np.ndarray, vertices: np.ndarray) -> float:
    """Signed distance from ``point`` to the convex hull of ``vertices`` (negative inside)."""
    hull = ConvexHull(vertices)
    inside = hull.equations[:, :2] @ point + hull.equations[:, 2]
    if np.all(inside <= 0):
        return float(np.max(inside))
    corners = vertices[hull.vertices]
    a, b = corners, np.roll(corners, -1, axis=0)
    ab = b - a
    s = np.clip(np.einsum("ij,ij->i", point - a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + s[:, None] * ab - point, axis=1)))


@dataclass(frozen=True)
class ZmpReport:
    max_violation: float  # m, max over rows of the signed distance to the support polygon
    mean_distance: float
    zmp: np.ndarray  # (N, 2)
    distance: np.ndarray  # (N,)


def zmp_check(ds: TrajectoryDataset) -> ZmpReport:
    """ZMP of every row against the support polygon of the feet flagged in ``ds.contacts``."""
    model = g1_model()
    data = mujoco.MjData(model)
    zmp = np.empty((len(ds), 2))
    for sl in ds.trajectory_slices():
        qvel, qacc = derivatives(ds.qpos[sl], ds.frequency)
        zmp[sl] = multibody_zmp(ds.qpos[sl], qvel, qacc)
    dist = np.empty(len(ds))
    for t in range(len(ds)):
        data.qpos[:] = ds.qpos[t]
        mujoco.mj_kinematics(model, data)
        feet = np.flatnonzero(ds.contacts[t])
        verts = np.concatenate([sole_points(model, data, f) for f in feet])
        dist[t] = polygon_distance(zmp[t], verts)
    return ZmpReport(float(dist.max()), float(dist.mean()), zmp, dist)


def site_positions(qpos: np.ndarray, sites: tuple[str, ...] = FOOT_SITES) -> np.ndarray:
    """World positions (N, len(sites), 3) of sites by forward kinematics of each row."""
    model = g1_model()
    data = mujoco.MjData(model)
    ids = [model.site(s).id for s in sites]
    out = np.empty((len(qpos), len(ids), 3))
    for t in range(len(qpos)):
        data.qpos[:] = qpos[t]
        mujoco.mj_kinematics(model, data)
        out[t] = data.site_xpos[ids]
    return out


@dataclass(frozen=True)
class SlideReport:
    max_displacement: float  # m, horizontal drift from the touch-down position
    max_speed: float  # m/s, horizontal


def foot_slide(ds: TrajectoryDataset) -> SlideReport:
    """Horizontal drift and speed of each sole site over each of its contact phases."""
    feet = site_positions(ds.qpos)[:, :, :2]
    disp = speed = 0.0
    for sl in ds.trajectory_slices():
        for f in range(feet.shape[1]):
            c = ds.contacts[sl, f]
            p = feet[sl, f]
            edges = np.flatnonzero(np.diff(np.concatenate([[0], c.astype(int), [0]])))
            for a, b in zip(edges[::2], edges[1::2]):
                run = p[a:b]
                disp = max(disp, float(np.max(np.linalg.norm(run - run[0], axis=1))))
                if b - a > 1:
                    v = np.linalg.norm(np.diff(run, axis=0), axis=1) * ds.frequency
                    speed = max(speed, float(v.max()))
    return SlideReport(disp, speed)


def collision_pairs(model: mujoco.MjModel) -> list[tuple[int, int]]:
    """Robot geom pairs on bodies that are not parent/child, not the same, not excluded."""
    excluded = set()
    for sig in model.exclude_signature:
        excluded.add((int(sig) >> 16, int(sig) & 0xFFFF))
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] != 0]
    pairs = []
    for i, g1 in enumerate(geoms):
        for g2 in geoms[i + 1 :]:
            b1, b2 = int(model.geom_bodyid[g1]), int(model.geom_bodyid[g2])
            if b1 == b2 or model.body_parentid[b1] == b2 or model.body_parentid[b2] == b1:
                continue
            if (min(b1, b2), max(b1, b2)) in excluded:
                continue
            pairs.append((g1, g2))
    return pairs


@dataclass(frozen=True)
class CollisionReport:
    min_distance: float  # m, negative = penetration
    pair: tuple[str, str]
    row: int


def self_collision(ds: TrajectoryDataset, distmax: float = 0.2) -> CollisionReport:
    """Smallest distance over all rows and checked geom pairs (capped at ``distmax``)."""
    model = g1_model()
    data = mujoco.MjData(model)
    pairs = collision_pairs(model)
    best = (distmax, pairs[0], 0)
    for t in range(len(ds)):
        data.qpos[:] = ds.qpos[t]
        mujoco.mj_kinematics(model, data)
        for g1, g2 in pairs:
            dist = mujoco.mj_geomDistance(model, data, g1, g2, distmax, None)
            if dist < best[0]:
                best = (dist, (g1, g2), t)
    g1, g2 = best[1]
    return CollisionReport(float(best[0]), (model.geom(g1).name, model.geom(g2).name), best[2])


@dataclass(frozen=True)
class IKReport:
    foot_position: float  # m, max |sole site - target|
    foot_orientation: float  # rad, max rotation angle between sole frame and flat target frame
    com: float  # m, max horizontal |CoM - plan|


def ik_error(
    ds: TrajectoryDataset, com_target: np.ndarray, feet_target: np.ndarray, feet_yaw: np.ndarray
) -> IKReport:
    """Forward kinematics of every row against the targets the IK was given (rows of ``ds``)."""
    model = g1_model()
    data = mujoco.MjData(model)
    sites = [model.site(s).id for s in FOOT_SITES]
    pelvis = model.body(G1.base_body).id
    pos = ori = com = 0.0
    for t in range(len(ds)):
        data.qpos[:] = ds.qpos[t]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        com = max(com, float(np.linalg.norm(data.subtree_com[pelvis, :2] - com_target[t])))
        for k, site in enumerate(sites):
            pos = max(pos, float(np.linalg.norm(data.site_xpos[site] - feet_target[t, k])))
            rot = data.site_xmat[site].reshape(3, 3)
            c, s = np.cos(feet_yaw[t, k]), np.sin(feet_yaw[t, k])
            target = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            cos_angle = np.clip(0.5 * (np.trace(target.T @ rot) - 1.0), -1.0, 1.0)
            ori = max(ori, float(np.arccos(cos_angle)))
    return IKReport(pos, ori, com)


@dataclass(frozen=True)
class ArmReport:
    max_joint_deviation: float  # rad, max |arm joint - pose| over rows
    min_hand_forward: float  # m, smallest hand-site x in the pelvis frame
    max_hand_forward: float
    min_hand_height: float  # m, hand-site z above the pelvis
    min_hand_separation: float  # m, distance between the two hand sites


def arm_pose_check(ds: TrajectoryDataset, pose: np.ndarray, arm_columns: np.ndarray) -> ArmReport:
    """How closely the arms hold ``pose`` (qpos columns ``arm_columns``) and where the hands are."""
    dev = float(np.max(np.abs(ds.qpos[:, arm_columns] - pose)))
    model = g1_model()
    data = mujoco.MjData(model)
    hands = [model.site(f"{s}_hand_site").id for s in SIDES]
    rel = np.empty((len(ds), 2, 3))
    for t in range(len(ds)):
        data.qpos[:] = ds.qpos[t]
        mujoco.mj_kinematics(model, data)
        rel[t] = (data.site_xpos[hands] - data.xpos[1]) @ data.xmat[1].reshape(3, 3)
    sep = np.linalg.norm(rel[:, 0] - rel[:, 1], axis=1)
    return ArmReport(
        dev, float(rel[..., 0].min()), float(rel[..., 0].max()), float(rel[..., 2].min()), float(sep.min())
    )
