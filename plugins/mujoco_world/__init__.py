import logging
import os

# MuJoCo picks its OpenGL backend when it is first imported: offscreen EGL (no display needed) for
# the depth camera (sensors=depth), unless the user chose another. Without a sensor nothing renders.
os.environ.setdefault("MUJOCO_GL", "egl")
# PyOpenGL, which MuJoCo's EGL backend imports, logs at INFO that its optional C accelerator is absent.
logging.getLogger("OpenGL.acceleratesupport").setLevel(logging.WARNING)

from plugins.mujoco_world.world import MujocoWorld  # noqa: E402

__all__ = ["MujocoWorld"]
