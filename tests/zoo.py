"""The object zoo (plugins/zoo/, conf/object/) measured in MuJoCo's own compiled model of each file:
its movable joints, the acted part's panel and handles, bounding box, front, closed limit, and
where the option places its front. ``python -m tests.zoo`` prints the table of docs/objects/zoo.md.

Rules (measurements of the file, not what the planner derives): the *panel* is the largest box of
the bodies the acted joint moves (by the area of its largest face; for a slide, the largest across
the slide where there is one: a drawer's front); the other collision geoms those bodies carry that
stand out of the panel's front face are its *handles*. The *front* is the panel's thinnest axis,
signed towards the side the panel moves to when it opens (a door sliding along its face:
towards the handle point that stands furthest off the panel's plane). The *closed* limit
is the one at which the panel's centre lies nearest to (or inside) the bounding box of the
object's static collision geoms; for a door sliding along its own face both limits are equally
near, and the table says so.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import yaml

from plugins import mjcf
from plugins.articulated import rot_z

ROOT = Path(__file__).resolve().parents[1]
ZOO = ROOT / "plugins" / "zoo"
OPTIONS = sorted((ROOT / "conf" / "object").glob("*.yaml"))
#: The Panda's shoulder (joint 2's axis) in its base frame; its reach from there is about 0.855 m.
SHOULDER = np.array([0.0, 0.0, 0.333])
#: simulator.home (conf/simulator/*.yaml): where the IK starts.
HOME = np.array([0.3, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398])


@dataclass(frozen=True)
class Measured:
    """One zoo option's object, in its file's root frame (metres, radians) unless said otherwise."""

    option: str
    joint: str
    kind: str                       # hinge | slide
    joints: dict[str, tuple[float, float]]
    panel: str                      # body (geom) of the panel
    handles: list[str]              # body/geom of the collision geoms the joint moves that stand out of the panel's front
    others: list[str]               # the rest the joint moves (a drawer's tray, a latch behind the door)
    panel_size: np.ndarray          # full edge lengths of the panel box, sorted descending
    bbox: np.ndarray                # 2 x 3: min, max corner of every collision geom at the closed limit
    front: np.ndarray               # unit vector, root frame
    closed: str                     # lower | upper | "either (slides along its face)"
    hinge: str                      # the hinge's side seen from the front: left | right ("" for a slide)
    front_centre: np.ndarray        # the panel's front face centre at the closed limit, root frame
    standoff: float                 # how far the handles stand off the panel's front face
    world_front: np.ndarray         # `front` turned as the task turns the file's root
    world_centre: np.ndarray        # `front_centre` where the task puts the file's root
    reach: float                    # distance of `world_centre` from the Panda's shoulder (joint 2, 0.333 m up)
    hand_down: bool                 # the hand's TCP reaches 5 cm in front of `world_centre`, pointing down (IK)


def option_config(path: Path) -> dict:
    """The option file's YAML, its ``${mpl_root:}`` resolved to the repository."""
    return yaml.safe_load(path.read_text().replace("${mpl_root:}", str(ROOT)))


def _collision(model: mujoco.MjModel, g: int) -> bool:
    return bool(model.geom_contype[g] or model.geom_conaffinity[g])


def _subtree(model: mujoco.MjModel, body: int) -> set[int]:
    out = {body}
    for b in range(body + 1, model.nbody):
        if model.body_parentid[b] in out:
            out.add(b)
    return out


def _corners(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> np.ndarray:
    """The 8 corners of the geom's own bounding box (MuJoCo's geom_aabb, geom frame) in the root frame."""
    centre, half = model.geom_aabb[g][:3], model.geom_aabb[g][3:]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    local = centre + signs * half
    return data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T


def _name(model: mujoco.MjModel, g: int) -> str:
    geom = model.geom(g).name or f"#{g}"
    kind = mujoco.mjtGeom(model.geom_type[g]).name.removeprefix("mjGEOM_").lower()
    return f"{mjcf.body_name(model, model.geom_bodyid[g])}/{geom} ({kind})"


def _at(model: mujoco.MjModel, data: mujoco.MjData, joint: int, value: float) -> None:
    data.qpos[:] = model.qpos0
    data.qpos[model.jnt_qposadr[joint]] = value
    mujoco.mj_kinematics(model, data)


def _box(points: np.ndarray) -> np.ndarray:
    """The points' axis-aligned bounding box: its min and max corners, 2 x 3."""
    return np.array([points.min(axis=0), points.max(axis=0)])


def _outside(point: np.ndarray, box: np.ndarray) -> float:
    return float(np.linalg.norm(np.maximum(0, np.maximum(box[0] - point, point - box[1]))))


def _area(model: mujoco.MjModel, g: int) -> float:
    return float(np.prod(np.sort(model.geom_size[g])[1:]))


def _panel(model: mujoco.MjModel, data: mujoco.MjData, joint: int, carried: list[int], static_box: np.ndarray) -> int:
    """The largest box the joint moves; for a slide, the largest across the slide if there is one
    (a drawer's front or back wall: of two that size, the one that comes further out of the static
    geoms' box at either limit, the front), else the largest (a door sliding along its face)."""
    boxes = [g for g in carried if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]
    if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_SLIDE:
        _at(model, data, joint, 0.0)
        axis = data.xmat[model.jnt_bodyid[joint]].reshape(3, 3) @ model.jnt_axis[joint]
        across = [g for g in boxes
                  if abs(data.geom_xmat[g].reshape(3, 3)[:, int(np.argmin(model.geom_size[g]))] @ axis) > 0.99]
        if across:
            biggest = max(_area(model, g) for g in across)
            fronts = [g for g in across if _area(model, g) > 0.99 * biggest]
            return max(fronts, key=lambda g: _farthest_out(model, data, joint, g, static_box))
    return max(boxes, key=lambda g: _area(model, g))


def _farthest_out(model: mujoco.MjModel, data: mujoco.MjData, joint: int, geom: int, box: np.ndarray) -> float:
    """How far the geom's centre lies outside ``box`` at the joint's limit where it lies furthest out."""
    out = []
    for value in model.jnt_range[joint]:
        _at(model, data, joint, value)
        out.append(_outside(data.geom_xpos[geom], box))
    return max(out)


def measure(option: Path) -> Measured:
    cfg = option_config(option)
    task = cfg["task"]
    path, joint_name = Path(task["object"]["file"]), task["object"]["joint"]
    model = mjcf.compile_mjcf(path, task["object"].get("angle", "auto"))
    data = mujoco.MjData(model)
    joint = model.joint(joint_name).id
    moving = _subtree(model, int(model.jnt_bodyid[joint]))
    geoms = [g for g in range(model.ngeom) if _collision(model, g)]
    carried = [g for g in geoms if model.geom_bodyid[g] in moving]
    static = [g for g in geoms if model.geom_bodyid[g] not in moving]
    low, high = model.jnt_range[joint]
    _at(model, data, joint, low)
    static_box = _box(np.concatenate([_corners(model, data, g) for g in static]))
    panel = _panel(model, data, joint, carried, static_box)

    def panel_frame(value: float) -> tuple[np.ndarray, np.ndarray]:
        """The panel's centre and its thinnest axis at the joint's ``value``."""
        _at(model, data, joint, value)
        return data.geom_xpos[panel].copy(), data.geom_xmat[panel].reshape(3, 3)[:, int(np.argmin(model.geom_size[panel]))].copy()

    distance = {limit: _outside(panel_frame(value)[0], static_box) for limit, value in (("lower", low), ("upper", high))}
    if abs(distance["lower"] - distance["upper"]) < 1e-6:
        closed, closed_value = "either (slides along its face)", low
    else:
        closed = min(distance, key=distance.__getitem__)
        closed_value = low if closed == "lower" else high
    open_value = high if closed_value == low else low
    centre, normal = panel_frame(closed_value)
    moved = float((panel_frame(open_value)[0] - centre) @ normal)
    if abs(moved) > 1e-3:  # a door or a drawer: its front is the side it opens towards
        normal = normal * np.sign(moved)
    else:  # a door sliding along its face: the side its handles stand out on
        _at(model, data, joint, closed_value)
        rest = [g for g in carried if g != panel]
        offsets = (np.concatenate([_corners(model, data, g) for g in rest]) - centre) @ normal
        normal = normal * np.sign(offsets[np.argmax(np.abs(offsets))])
    _at(model, data, joint, closed_value)
    bbox = _box(np.concatenate([_corners(model, data, g) for g in geoms]))
    front_centre = centre + normal * float(np.min(model.geom_size[panel]))
    stand = {g: float(np.max((_corners(model, data, g) - front_centre) @ normal)) for g in carried if g != panel}
    handles = [g for g, off in stand.items() if off > 1e-3]  # standing out of the front face
    others = [g for g in stand if g not in handles]
    standoff = max((stand[g] for g in handles), default=0.0)
    hinge = ""
    if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_HINGE:  # seen from the front: the viewer's left is up x (-front)
        side = (data.xanchor[joint] - centre) @ np.cross([0.0, 0.0, 1.0], -normal)
        hinge = "left" if side > 0 else "right"
    # Where the task puts the file's root: the object frame (plugins.object_model's layout) at the nominal pose.
    from plugins.object_file import user_object

    found = user_object(task["object"])
    assert found is not None
    position, yaw = found.layout.root(np.asarray(task.get("nominal_position", [0.0, 0.0, 0.0])), float(task.get("nominal_yaw", np.pi)))
    world_centre = rot_z(yaw) @ front_centre + position
    return Measured(
        option=option.stem, joint=joint_name, kind="hinge" if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_HINGE else "slide",
        joints={mjcf.joint_name(model, j): tuple(map(float, model.jnt_range[j])) for j in range(model.njnt)
                if mjcf.joint_name(model, j) in mjcf.movable_joints(model)},
        panel=_name(model, panel), handles=[_name(model, g) for g in handles], others=[_name(model, g) for g in others],
        panel_size=np.sort(2 * model.geom_size[panel])[::-1], bbox=bbox, front=normal, closed=closed, hinge=hinge,
        front_centre=front_centre, standoff=standoff, world_front=rot_z(yaw) @ normal, world_centre=world_centre,
        reach=float(np.linalg.norm(world_centre - SHOULDER)),
        hand_down=reaches_pointing_down(world_centre + 0.05 * (rot_z(yaw) @ normal)))


@functools.cache
def _panda():
    from plugins.panda import PandaModel

    return PandaModel(collision=False)


def reaches_pointing_down(point: np.ndarray) -> bool:
    """Whether the Panda's TCP reaches ``point`` with the hand pointing straight down, turned about
    the vertical by any of 8 angles (damped least-squares IK from the home pose, within the joint limits)."""
    import pinocchio as pin

    down = np.diag([1.0, -1.0, -1.0])  # the hand's z along -z
    return any(_panda().ik(pin.SE3(rot_z(a) @ down, np.asarray(point, dtype=float)), HOME, max_iters=200).success
               for a in np.linspace(0, 2 * np.pi, 8, endpoint=False))


@functools.cache
def _door_lock() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mjcf.compile_mjcf(ZOO / "robosuite/models/assets/objects/door_lock.xml")
    return model, mujoco.MjData(model)


def latch_contact(hinge: float, latch: float) -> bool:
    """Whether robosuite's locked door, its hinge and latch at these values (rad), has its latch
    (geoms ``latch``, ``latch_tip``) in the frame (``l_frame``, ``r_frame``), penetrating."""
    model, data = _door_lock()
    data.qpos[model.joint("hinge").qposadr[0]], data.qpos[model.joint("latch_joint").qposadr[0]] = hinge, latch
    mujoco.mj_forward(model, data)
    latch_geoms = {model.geom(n).id for n in ("latch", "latch_tip")}
    frame = {model.geom(n).id for n in ("l_frame", "r_frame")}
    return any({c.geom1, c.geom2} & latch_geoms and {c.geom1, c.geom2} & frame and c.dist < 0 for c in data.contact[:data.ncon])


def latch_stop(latch: float) -> float | None:
    """The hinge angle at which the locked door, closed from its open limit (0.4 rad) with the
    latch held at ``latch``, first meets the frame with its latch (1 mrad steps); None: never."""
    return next((float(a) for a in np.linspace(0.4, 0.0, 401) if latch_contact(a, latch)), None)


def _v(values) -> str:
    return "[" + ", ".join(f"{v:+.3f}".replace("+0.000", "0").replace("-0.000", "0") for v in values) + "]"


def table() -> str:
    """The measured table (markdown), one row per option."""
    rows = ["| option | joint | movable joints (range) | panel (size, m) | handles (standoff, m) | other moving parts "
            "| bounding box (root frame, m) | front | closed | hinge side | front centre in world | from the shoulder (m) "
            "| hand down 5 cm in front |", "|" + "---|" * 13]
    for option in OPTIONS:
        m = measure(option)
        joints = "; ".join(f"{k} [{a:g}, {b:g}]" for k, (a, b) in m.joints.items())
        rows.append(f"| {m.option} | {m.joint} ({m.kind}) | {joints} | {m.panel} {_v(m.panel_size)} | "
                    f"{'; '.join(m.handles) or '-'} ({m.standoff:.3f}) | {'; '.join(m.others) or '-'} | "
                    f"{_v(m.bbox[0])} to {_v(m.bbox[1])} | {_v(m.front)} | {m.closed} | {m.hinge or '-'} | "
                    f"{_v(m.world_centre)} | {m.reach:.2f} | {'reached' if m.hand_down else 'not reached'} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(table())
    print(f"\nrobosuite_door_lock: closed from 0.4 rad, the latch meets the frame at {latch_stop(0.0):.3f} rad (latch at 0); "
          f"held at 1.23 rad: {latch_stop(1.23)}, at 1.2 rad: {latch_stop(1.2)}")
