"""Pictures of a World: TinyRenderer frames (CPU, headless), PNG files, and storyboards."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from afford.sim.quiet import pybullet as p

if TYPE_CHECKING:
    from afford.sim.world import World

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Camera:
    """An orbit camera: looks at `target` from `distance`, turned by yaw, tilted by pitch (deg)."""

    target: Vec3
    distance: float
    yaw_deg: float = 30.0
    pitch_deg: float = -55.0
    fov_deg: float = 55.0

    @classmethod
    def overview(cls, room_size: float) -> Camera:
        """The whole room, from above at an angle."""
        return cls((0.0, -0.1 * room_size, 0.0), 1.25 * room_size, yaw_deg=20.0, pitch_deg=-60.0)

    @classmethod
    def framing(cls, point, distance: float = 1.6, *, yaw_deg: float = 30.0, pitch_deg: float = -40.0) -> Camera:
        """A close view of a point (an object, the agent's hand)."""
        x, y, z = (float(v) for v in point)
        return cls((x, y, z), distance, yaw_deg=yaw_deg, pitch_deg=pitch_deg)


def render_frame(world: World, *, width: int = 320, height: int = 240, camera: Camera | None = None) -> np.ndarray:
    cam = camera if camera is not None else Camera.overview(world.room_size)
    c = world.client
    view = p.computeViewMatrixFromYawPitchRoll(
        cam.target, cam.distance, cam.yaw_deg, cam.pitch_deg, 0.0, 2, physicsClientId=c
    )
    proj = p.computeProjectionMatrixFOV(cam.fov_deg, width / height, 0.05, 50.0, physicsClientId=c)
    _, _, rgba, _, _ = p.getCameraImage(
        width,
        height,
        view,
        proj,
        shadow=0,
        lightDirection=(0.4, -0.6, 1.0),
        renderer=p.ER_TINY_RENDERER,
        flags=p.ER_NO_SEGMENTATION_MASK,
        physicsClientId=c,
    )
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()


def save_png(rgb: np.ndarray, path) -> Path:
    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.asarray(rgb, dtype=np.uint8)).save(path)
    return path


def storyboard(
    frames: Sequence[np.ndarray], titles: Sequence[str], path, *, columns: int = 4, dpi: int = 100
) -> Path:
    """Lay RGB frames out on a grid, each under its title, in one PNG (matplotlib Agg)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if len(frames) != len(titles):
        raise ValueError(f"{len(frames)} frames but {len(titles)} titles")
    if not frames:
        raise ValueError("a storyboard needs at least one frame")
    columns = max(1, min(columns, len(frames)))
    rows = -(-len(frames) // columns)
    h, w = frames[0].shape[:2]
    title_in = 0.3  # inches above each frame for its title
    fig = Figure(figsize=(columns * w / dpi, rows * (h / dpi + title_in)), dpi=dpi)
    FigureCanvasAgg(fig)
    for i, (img, title) in enumerate(zip(frames, titles, strict=True)):
        ax = fig.add_subplot(rows, columns, i + 1)
        ax.imshow(img)
        ax.set_title(title, fontsize=9)
        ax.set_axis_off()
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.01, top=1 - 0.05 / rows, wspace=0.03, hspace=0.15)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path
