"""The camera's scene: a lone shingle on the deck, or the shingle in a laid roof (issue 16).

``sim.localisation.vision.scene`` (:class:`VisionSceneConfig`). ``kind: roof`` (the default
of the in-flight camera) draws what a roofer's shingle lies in: the courses below at the
exposure, each offset along the eave by the laying pattern (roofing.md, "Laying pattern":
5 in "best all-around", 6 in half tab), the already-laid neighbours of the target's course
on its left (nailing works across from the previous shingle, roofing.md "Nailing"), the
right neighbour only when configured, all in the same asphalt with a small per-shingle tone
variation, with the thin shadow every 3 mm step casts (dark-on-dark edges). ``kind: lone``
is the shingle alone on the light deck (the dataset's and the tests' older scene).
"""

from __future__ import annotations

from pydantic import Field

from aeroroof.config.base import Frozen

__all__ = ["SCENE_RNG_TAG", "VisionSceneConfig"]

#: Tag of the scene's tone generator (``default_rng([seed, tag])``): never the world's.
SCENE_RNG_TAG = 16_003


class VisionSceneConfig(Frozen):
    """What the camera's scene holds around the target shingle (module doc)."""

    kind: str = Field(
        "roof",
        pattern="^(roof|lone)$",
        description="roof: the target among its courses below and neighbours (what a real "
        "roof shows); lone: the target alone on the deck (light OSB around its dark edges)",
    )
    courses_below: int = Field(
        3,
        ge=0,
        le=4,
        description="courses drawn below the target's (-): 3 fill the view's lower part at "
        "1.5 m (3 x 127 mm exposure); 0 is the first course on the deck (its eave edge light). "
        "They are drawn past the mission deck's eave where needed: the mission's one shingle "
        "stands for one in a course up a real roof (visual only, no physics)",
    )
    course_offset_m: float = Field(
        0.127,
        ge=0.0,
        le=0.5,
        description="offset of each course along the eave against the one above (m): 5 in, "
        "roofing.md 'Laying pattern' ('best all-around'; 6 in = half tab also common)",
    )
    left_laid: int = Field(
        2,
        ge=0,
        le=3,
        description="neighbours laid on the target's left in its course (-): shingles are laid "
        "and nailed across from the previous one (roofing.md 'Nailing')",
    )
    right_laid: int = Field(
        0,
        ge=0,
        le=3,
        description="neighbours already laid on the target's right (-): 0, the course is "
        "laid from left to right and the target is its last shingle",
    )
    joint_gap_m: float = Field(
        0.004,
        ge=0.0,
        le=0.02,
        description="gap between the ends of neighbours in a course (m): strips are butted "
        "loosely (assumption, within the +-1/4 in length tolerance of roofing.md); the gap "
        "shows the shadowed course below: the joint's dark line",
    )
    edge_shadow_m: float = Field(
        0.005,
        ge=0.0,
        le=0.02,
        description="width of the shadow at the foot of each shingle edge on the surface "
        "below it (m): the 3 mm step's own shadow (3 mm / tan(elevation): 1.7 mm at 60 deg "
        "sun, 11 mm at 15 deg) and the occluded sky at its foot, plus the dark butt face; 5 mm "
        "is an assumption between them; this is the dark-on-dark edge the detector sees",
    )
    edge_shadow_gray: float = Field(
        0.3,
        gt=0.0,
        le=1.0,
        description="brightness of that shadow against the lit asphalt (-): the direct sun "
        "and half the sky occluded, some interreflection (assumption)",
    )
    tone_spread: float = Field(
        0.06,
        ge=0.0,
        le=0.3,
        description="per-shingle brightness spread (-, uniform +-): granule colour varies "
        "between bundles (assumption; blends of a few percent are visible on real roofs)",
    )
