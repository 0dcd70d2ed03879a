import subprocess
import sys

import numpy as np
from PIL import Image

from afford.geometry.poses import AgentPose
from afford.sim import Camera, storyboard


def test_render_writes_a_png_showing_objects_and_agent(make_world, specs, tmp_path):
    world = make_world([specs.obj("cube", "cube", 1.0, 0.0), specs.obj("slab", "slab", -1.0, 1.0)],
                       [specs.furniture("sofa", "sofa", 0.0, 2.0)], agent=AgentPose(0.0, -1.0, 0.5))
    path = world.render(tmp_path / "room.png", width=320, height=240)
    img = np.asarray(Image.open(path).convert("RGB"))
    assert img.shape == (240, 320, 3)
    assert img.std() > 10  # not blank
    red = (img[..., 0] > 150) & (img[..., 1] < 100) & (img[..., 2] < 100)
    assert red.sum() > 3  # the cube's colour is there


def test_frame_can_frame_a_point(make_world, specs):
    world = make_world([specs.obj("cube", "cube", 1.0, 0.0)])
    close = world.frame(width=160, height=120, camera=Camera.framing((1.0, 0.0, 0.05), distance=0.6))
    red = (close[..., 0] > 150) & (close[..., 1] < 100) & (close[..., 2] < 100)
    assert close.shape == (120, 160, 3) and close.dtype == np.uint8
    assert red.mean() > 0.02  # the cube fills a good part of a close-up


def test_storyboard_composes_titled_frames(make_world, tmp_path):
    world = make_world()
    frames = [world.frame(width=160, height=120) for _ in range(3)]
    path = storyboard(frames, ["start", "1. move", "2. pick"], tmp_path / "board.png", columns=2)
    img = Image.open(path)
    assert img.width > 160 and img.height > 120


def test_importing_the_simulator_prints_nothing():
    code = "import afford.sim, numpy; import afford.geometry"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout == "" and out.stderr == ""
