"""What the renderer spends its time on, as switches (the defaults are the replay's).

On Mesa's llvmpipe (OpenGL on the CPU, what a machine without a GPU renders with) the shadow
map and multisampling cost most of a frame; ``bench/render_speed.py`` measures each switch
(bench/RESULTS.md, ``## render_speed``). The defaults keep the replay above 20 frames per
second at 640x480 on two cores: no shadows, no reflections, no multisampling, the skybox on
(a gradient texture, cheap), the offscreen buffer the frame's size.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["RenderQuality"]

#: MuJoCo's default shadow-map size (pixels), used when shadows are on.
SHADOW_MAP_PX = 4096


@dataclass(frozen=True)
class RenderQuality:
    """Rendering switches.

    Attributes
    ----------
    shadows : bool
        Shadow mapping (the lights cast shadows).
    reflections : bool
        Planar reflections (a reflective ground).
    skybox : bool
        The sky gradient behind the scene.
    multisamples : int
        MSAA samples of the offscreen buffer (0: none).
    buffer_px : tuple of int or None
        Offscreen buffer width and height (pixels); None: the frame's size.
    """

    shadows: bool = False
    reflections: bool = False
    skybox: bool = True
    multisamples: int = 0
    buffer_px: tuple[int, int] | None = None
