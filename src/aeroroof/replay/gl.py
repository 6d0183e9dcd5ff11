"""The OpenGL context of the offscreen renderer: the user's ``MUJOCO_GL``, else EGL, else OSMesa.

MuJoCo's Python package picks its context class from ``MUJOCO_GL`` when it is first imported
(GLFW when unset, which needs a display). The replay runs headless, so when the user has not
set ``MUJOCO_GL`` it chooses here: EGL (a GPU, or Mesa's llvmpipe on the CPU: no GPU needed),
then OSMesa (``libosmesa6``). PyOpenGL binds one platform per process (``PYOPENGL_PLATFORM``),
so the fallback is tried only when EGL failed before PyOpenGL was loaded.
"""

from __future__ import annotations

import os
import sys
from typing import Any

from aeroroof.config.errors import ConfigError

__all__ = ["GLUnavailableError", "make_context", "probe"]

#: Side of the context :func:`probe` makes (pixels).
PROBE_PX = 16
#: Backends tried in order when MUJOCO_GL is not set.
FALLBACK_ORDER = ("egl", "osmesa")


class GLUnavailableError(ConfigError):
    """No OpenGL context could be made; the message says what was tried."""


def _context_class(name: str) -> Any:
    if name == "egl":
        from mujoco.egl import GLContext
    elif name == "osmesa":
        from mujoco.osmesa import GLContext
    else:
        from mujoco.rendering.classic.gl_context import GLContext
    return GLContext


def make_context(width: int, height: int) -> tuple[Any, str]:
    """Make and make current an offscreen GL context of at least ``width x height`` pixels.

    Returns
    -------
    context, backend : object, str
        The context (call ``free()`` when done) and the backend's name.

    Raises
    ------
    GLUnavailableError
        When no backend works.
    """
    user = os.environ.get("MUJOCO_GL", "").strip().lower()
    names = (user,) if user else FALLBACK_ORDER
    tried = []
    for name in names:
        if tried and "OpenGL" in sys.modules:
            break  # PyOpenGL is bound to the first platform tried
        try:
            ctx = _context_class(name)(width, height)
            ctx.make_current()
            return ctx, name or "glfw"
        except Exception as err:  # any backend failure: try the next, report all
            tried.append(f"{name or 'glfw'}: {type(err).__name__}: {err}")
    how = f"MUJOCO_GL={user!r}" if user else "MUJOCO_GL unset, tried " + ", ".join(names)
    raise GLUnavailableError(
        f"no OpenGL context for the offscreen renderer ({how}): "
        + "; ".join(tried)
        + ". Install Mesa's EGL (libegl1 + libgl1-mesa-dri) or libosmesa6, or set MUJOCO_GL"
    )


def probe() -> str:
    """Make and free a small context: fail now (before a long flight) rather than after.

    Returns
    -------
    str
        The backend that works.
    """
    ctx, name = make_context(PROBE_PX, PROBE_PX)
    ctx.free()
    return name
