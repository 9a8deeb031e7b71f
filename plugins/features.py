"""Feature sets for the learned ``best`` network: the paper's ``features=f1`` and ``features=f2``,
and ``features=f3`` (F2 and the depth image at the selection).

Observation layout (15): end-effector position (0:3) and quaternion w,x,y,z (3:7), joints
(7:14), door angle (14). Plan context (14 + modes): the plan's next end-effector waypoint (0:7),
its final one (7:14) and, for a planner of several contact modes, the plan's mode as a one-hot
(14:14 + modes), as ``mpl.method.execution.plan_context`` gives them. Each set's ``dim`` counts
the mode's numbers (``modes``, which the config sets from the planner's: ``${mpl_modes:}``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mpl.core.checks import integer
from mpl.core.geometry import interpolate_pose
from mpl.method.dataset import IMAGE_DTYPE
from mpl.method.interfaces import FeatureSet

EE = slice(0, 7)
EE_POSITION = slice(0, 3)
JOINTS = slice(7, 14)
FINAL_EE = slice(7, 14)  # of a plan context


class _Features:
    """What the feature sets here share: the mode one-hot's length (``modes``, in ``dim``) and the
    image input of one that reads images (``images``)."""

    images = False
    dim = 0  # the class's: without modes (the paper's sizes)

    def __init__(self, modes: int = 0) -> None:
        self.modes = integer("features.modes", modes, 0)
        self.dim = type(self).dim + self.modes

    def image(self, depth: np.ndarray) -> np.ndarray:
        """The network's image input: float32 metres, rounded through float16 as datasets store
        images, so a model sees at selection exactly what it was trained on."""
        return np.asarray(depth, dtype=IMAGE_DTYPE).astype(np.float32)


class F1(_Features):
    """F1 (29): the current observation (15), the next (7) and the final (7) end-effector waypoint
    (and the plan's mode)."""

    dim = 29
    history = 1

    def __call__(self, window: np.ndarray, context: np.ndarray) -> np.ndarray:
        return np.concatenate([window[..., -1, :], context], axis=-1)


class F2(_Features):
    """F2 (175) = F1 (29) + plan-relative terms (21) + the 5 previous observations (5 x 25).

    The paper lists F2's parts but not a layout that gives 175. This one (for a planner of
    several modes, F1's mode one-hot shifts what follows by ``modes``):

    - [0:29]    F1;
    - [29:36]   the midpoint end-effector pose between the current and the final one
                (position halfway, orientation by slerp at 0.5);
    - [36:43]   current end-effector pose minus the next waypoint (all 7 numbers);
    - [43:50]   current end-effector pose minus the final waypoint;
    - [50:175]  for each of the 5 previous observations, newest first (t-1 ... t-5): the
                observation (15), then how the end-effector position (3) and the joints (7)
                moved from it to the observation after it (10): 25 numbers each.

    The history lets the network see how the robot and door respond, which is what can tell
    one cabinet hypothesis from another; at an episode's start the window is padded by
    repeating the first observation (differences 0).
    """

    dim = 175
    history = 6
    previous = 5

    def __call__(self, window: np.ndarray, context: np.ndarray) -> np.ndarray:
        current, next_ee, final_ee = window[..., -1, :], context[..., EE], context[..., FINAL_EE]
        ee = current[..., EE]
        parts = [
            current,
            context,
            interpolate_pose(ee, final_ee, 0.5),
            ee - next_ee,
            ee - final_ee,
        ]
        for j in range(1, self.previous + 1):
            older, newer = window[..., -1 - j, :], window[..., -j, :]
            parts += [older, newer[..., EE_POSITION] - older[..., EE_POSITION], newer[..., JOINTS] - older[..., JOINTS]]
        return np.concatenate(parts, axis=-1)


class F3(F2):
    """F3 = F2 (175) and the depth image observed at the selection (``sensors=depth``), which the
    model's CNN branch encodes (:class:`mpl.method.learning.DepthEncoder`).

    The camera sees where the object really is, which each plan's hypothesis only guesses: with
    the image beside the plan's waypoints, ``best`` can learn which hypothesis fits.
    """

    images = True


if TYPE_CHECKING:  # the type checker holds them to the Protocol (mpl.method.interfaces.FeatureSet)
    _featuresets: list[type[FeatureSet]] = [F1, F2, F3]
