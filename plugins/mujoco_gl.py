"""MuJoCo, imported after its OpenGL backend is chosen (MuJoCo reads ``MUJOCO_GL`` when it is
first imported): plugins take ``mujoco`` from here, or import this module before MuJoCo.

Offscreen EGL (no display needed) for the depth camera (sensors=depth), unless the user chose
another. Without a sensor nothing renders.
"""

import logging
import os

os.environ.setdefault("MUJOCO_GL", "egl")
# Mesa's llvmpipe (EGL on a machine without a GPU) rasterises with one thread per core by default;
# episodes already run one worker per core, and a 128 x 96 depth frame gains nothing from more
# threads: one each keeps the workers from competing (F3 episodes 1.97x -> 1.66x an F2 episode's time).
os.environ.setdefault("LP_NUM_THREADS", "1")
# PyOpenGL, which MuJoCo's EGL backend imports, logs at INFO that its optional C accelerator is absent.
logging.getLogger("OpenGL.acceleratesupport").setLevel(logging.WARNING)

import mujoco  # noqa: E402

__all__ = ["mujoco"]
