"""Where a dropped object came to rest, against where it was meant to: the one landing error.

Execution (did the drop land where the plan put it), task judging (does the target rest at the
goal) and learning (did an attempt come to rest upright on the floor; did a held-out drop land on
its target) all measure a drop with :func:`landing_error` and read its verdicts here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from afford.geometry.poses import Pose

LANDING_TOLERANCE = 0.05  # m (x-y): a drop resting farther than this from its planned pose missed it
UPRIGHT_COS = math.cos(math.radians(15.0))  # a body tilted less than 15 deg stands upright
FLOOR_TOLERANCE = 0.01  # m above its planned centre height a resting object still counts as on it


@dataclass(frozen=True)
class Landing:
    """How a resting pose differs from the planned one."""

    xy: float  # m: planar distance between the centres
    dz: float  # m: resting centre height minus planned (signed: positive is above)
    upright_cos: float  # cosine between the body's z axis and the world's

    @property
    def on_target(self) -> bool:
        """Within LANDING_TOLERANCE (x-y) of the planned pose."""
        return self.xy <= LANDING_TOLERANCE

    @property
    def missed(self) -> bool:
        return not self.on_target

    @property
    def upright(self) -> bool:
        return self.upright_cos > UPRIGHT_COS

    @property
    def on_floor(self) -> bool:
        """Upright and no higher than planned (the planned pose being on the floor)."""
        return self.upright and self.dz < FLOOR_TOLERANCE

    def within(self, xy: float, z: float) -> bool:
        """Within `xy` (planar) and `z` (height, either way) of the planned pose."""
        return self.xy <= xy and abs(self.dz) <= z


def landing_error(rest: Pose, planned: Pose) -> Landing:
    """The landing of a body resting at `rest` that was meant to rest at `planned`."""
    return Landing(
        xy=math.hypot(rest.x - planned.x, rest.y - planned.y),
        dz=rest.z - planned.z,
        upright_cos=rest.upright_cosine(),
    )
