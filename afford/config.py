"""Typed configuration: the object catalogue and the world's constants, loaded from YAML.

YAML supplies values only. Every model forbids unknown keys, so a typo fails at load time with
a one-line :class:`ConfigError` naming the file and the field.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Literal, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

PACKAGE_ROOT = Path(__file__).resolve().parent
REPO_ROOT = PACKAGE_ROOT.parent
CONFIG_DIR = PACKAGE_ROOT / "configs"  # shipped inside the package (works from a wheel)


class ConfigError(ValueError):
    """A configuration file is missing, malformed or holds a bad value."""


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


Vec3 = tuple[float, float, float]
RGBA = tuple[float, float, float, float]


SizeClass = Literal["small", "medium", "large"]
Behaviour = Literal["rolls", "topples", "bounces", "slides", "off-centre", "heavy", "stable"]


class ObjectType(Strict):
    """A movable object type. `grip` is its pivot: where the hand holds it, in the object's frame
    (metres from its bounding-box centre), like a Unity pivot in AI2-Thor. `size` is the full
    extent along x, y, z; for a cylinder x and y are its diameter.

    A `mesh` object is built from a file inside the pybullet wheel (`mesh`, relative to
    pybullet_data), scaled per axis by `scale` and turned `upright` (roll, pitch, yaw, radians) so
    that z is up. Its `size` is its bounding box after that, computed from the file when left out
(which imports afford.sim.meshes; the shipped catalogue writes it out, so loading it does not);
    its centre of mass and inertia are the mesh's own (afford.sim.meshes), never the box's.
    `size_class` and `behaviour` are for scene generators and tests (what a type is for and what
    it tends to do when dropped), never for samplers."""

    shape: Literal["box", "cylinder", "mesh"] = "box"
    size: Vec3
    mass: float = Field(gt=0)
    friction: float = Field(default=0.5, ge=0)
    restitution: float = Field(default=0.0, ge=0, le=1)
    rolling_friction: float | None = Field(default=None, ge=0)  # None: the shape's default
    spinning_friction: float | None = Field(default=None, ge=0)
    grip: Vec3 = (0.0, 0.0, 0.0)
    color: RGBA = (0.8, 0.5, 0.2, 1.0)
    pickupable: bool = True
    mesh: str | None = None
    visual_mesh: str | None = None  # a finer mesh to draw (defaults to `mesh`)
    collision: Literal["mesh", "sphere"] = "mesh"  # a mesh's collision shape (see afford.sim.bodies)
    scale: Vec3 = (1.0, 1.0, 1.0)
    upright: Vec3 = (0.0, 0.0, 0.0)
    size_class: SizeClass | None = None  # None: from the largest extent (see `klass`)
    behaviour: tuple[Behaviour, ...] = ()

    @model_validator(mode="before")
    @classmethod
    def _mesh_size(cls, data):
        if isinstance(data, dict) and data.get("shape") == "mesh":
            if not data.get("mesh"):
                raise ValueError("a mesh object needs `mesh`: a file path relative to pybullet_data")
            scale = data.get("scale", (1.0, 1.0, 1.0))
            if isinstance(scale, int | float):
                scale = (float(scale),) * 3
            data = {**data, "scale": tuple(scale)}
            if "size" not in data:
                from afford.sim.meshes import mesh_geometry

                geo = mesh_geometry(data["mesh"], tuple(data["scale"]), tuple(data.get("upright", (0, 0, 0))))
                data["size"] = tuple(round(2 * h, 6) for h in geo.half_extents)
        return data

    @model_validator(mode="after")
    def _check(self) -> ObjectType:
        if min(self.size) <= 0:
            raise ValueError("size must be positive on every axis")
        if self.shape == "cylinder" and self.size[0] != self.size[1]:
            raise ValueError("a cylinder's size must have x == y (its diameter)")
        if self.shape != "mesh" and (self.mesh or self.visual_mesh):
            raise ValueError("`mesh` is only for shape: mesh")
        if self.collision == "sphere" and (self.shape != "mesh" or max(self.size) - min(self.size) > 0.01):
            raise ValueError("collision: sphere is for a round mesh (extents within 1 cm of each other)")
        if min(self.scale) <= 0:
            raise ValueError("scale must be positive on every axis")
        for g, s in zip(self.grip, self.size, strict=True):
            if abs(g) > s / 2 + 1e-9:
                raise ValueError("grip point must lie inside the object's box")
        return self

    @property
    def half_extents(self) -> Vec3:
        return (self.size[0] / 2, self.size[1] / 2, self.size[2] / 2)

    @property
    def klass(self) -> SizeClass:
        """The size class: given, or by the largest extent (< 12 cm small, < 25 cm medium)."""
        if self.size_class is not None:
            return self.size_class
        extent = max(self.size)
        return "small" if extent < 0.12 else "medium" if extent < 0.25 else "large"


class FurnitureType(Strict):
    """Static furniture (mass 0): an axis-aligned box in its own frame."""

    size: Vec3
    color: RGBA = (0.45, 0.35, 0.3, 1.0)


class CabinetType(Strict):
    """Static furniture with a hinged door (afford.sim.articulated). `size` is the carcass's outer
    extent: depth along its x axis (the front faces +x), width along y, height along z. The door,
    `door_thickness` thick, covers the front and turns about a vertical hinge at the front's -y edge
    by up to `max_open_deg`. A `transparent` (glass) door shows what is inside when closed."""

    size: Vec3
    wall: float = Field(default=0.02, gt=0)
    door_thickness: float = Field(default=0.02, gt=0)
    max_open_deg: float = Field(default=90.0, gt=0, le=180)
    transparent: bool = False
    color: RGBA = (0.55, 0.45, 0.35, 1.0)
    door_color: RGBA = (0.65, 0.5, 0.35, 1.0)

    @model_validator(mode="after")
    def _check(self) -> CabinetType:
        if min(self.size) <= 2 * self.wall:
            raise ValueError("size must exceed twice the wall thickness on every axis")
        return self


class Catalogue(Strict):
    objects: dict[str, ObjectType]
    furniture: dict[str, FurnitureType]
    cabinets: dict[str, CabinetType] = Field(default_factory=dict)  # furniture with a hinged door

    def digest(self) -> str:
        """A stable hash of the catalogue's physical content (models record it)."""
        blob = json.dumps(self.model_dump(mode="json"), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


class WorldConfig(Strict):
    """The agent's body and the physics constants shared by every task.

    The hand follows AI2-Thor's (ai2thor.allenai.org/ithor/documentation/interactive-physics and
    .../actions/held-object-manipulation; PhysicsRemoteFPSAgentController.CheckIfAgentCanMoveHand):
    - PickupObject teleports the object into the hand "at a default position in front of the agent
      camera": here `hand_reach` ahead of the agent's axis at `default_hand_height`, held at the
      object's pivot (catalogue `grip`). It fails if the object there would clip into anything.
    - MoveHeldObject{Up,Down,...} moves the hand only while holding, only to where the held object
      stays in the camera's view, within visibilityDistance of the camera, and where it collides
      with nothing on the way or at the end. DropHandObject fails unless the held object is clear
      of every collision, "most importantly the agent's". Drop takes one such move, up or down.
    - The figures: the eye at 1.5 m looks down `camera_pitch_deg` = 30 deg (one LookDown, AI2-Thor
      clamps the horizon to [-30, 60]) with a 90 deg field of view, so the view's top edge passes
      15 deg below the horizon: 0.45 m ahead that is 1.5 - 0.45 tan 15 = 1.38 m, and
      `max_hand_height` = 1.35 m keeps a held object in view. Nothing in AI2-Thor's view or range
      rule stops the hand going lower; what does is the body: the agent does not crouch to drop
      (its default stance), and a human-sized arm (shoulder 1.3 m, arm 0.7 m) 0.45 m ahead reaches
      down to 1.3 - sqrt(0.7^2 - 0.45^2) = 0.76 m, so `min_hand_height` = 0.75 m. The default hold,
      0.9 m, is AI2-Thor's kind of default: below and in front of the camera, inside that range.
    - DropHandObject only lets go; AI2-Thor gives no velocity (ThrowObject does). A real hand opening
      does: `release_noise` = 0.05 m/s (sd per horizontal axis) is fingers parting at a few cm/s,
      and `release_spin_noise` = 0.1 rad/s (sd per axis) their uneven parting, about a tenth of a
      turn per second on a 10 cm object. What makes a drop unreliable is mostly the fall itself:
      from 0.75-1.35 m a dropped object meets the floor at 3-5 m/s and bounces, rolls or topples
      as its shape, centre of mass and contact decide; that is the paper's "drops are unreliable".
    """

    room_size: float = Field(default=6.0, gt=1.0)
    wall_height: float = Field(default=1.0, gt=0)
    agent_radius: float = Field(default=0.2, gt=0)
    agent_height: float = Field(default=1.5, gt=0)
    eye_height: float = Field(default=1.5, gt=0)
    field_of_view_deg: float = Field(default=90.0, gt=0, le=360)
    camera_pitch_deg: float = Field(default=30.0, ge=-30, le=60)  # AI2-Thor's horizon clamp
    visibility_range: float = Field(default=1.5, gt=0)  # AI2-Thor's default visibilityDistance
    hand_reach: float = Field(default=0.45, gt=0)
    default_hand_height: float = Field(default=0.9, gt=0)
    min_hand_height: float = Field(default=0.75, gt=0)
    max_hand_height: float = Field(default=1.35, gt=0)
    release_noise: float = Field(default=0.05, ge=0)
    release_spin_noise: float = Field(default=0.1, ge=0)
    time_step: float = Field(default=1.0 / 240.0, gt=0)
    max_settle_steps: int = Field(default=2000, gt=0)

    @model_validator(mode="after")
    def _check_hand(self) -> WorldConfig:
        if self.min_hand_height > self.max_hand_height:
            raise ValueError(f"min_hand_height {self.min_hand_height} > max_hand_height {self.max_hand_height}")
        return self


def load_yaml(path: Path | str) -> dict:
    """Read a YAML mapping, turning every failure into a one-line ConfigError."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"{path}: no such file")
    if path.is_dir():
        raise ConfigError(f"{path}: is a directory, expected a YAML file")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        raise ConfigError(f"{path}{where}: not valid YAML: {getattr(exc, 'problem', exc)}") from None
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: not a text file") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    return data


M = TypeVar("M", bound=BaseModel)


def validate(model: type[M], data: dict, source: str) -> M:
    """Build `model` from `data`; on failure, one line naming the source and each bad field."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        parts = []
        for err in exc.errors():
            field = ".".join(str(x) for x in err["loc"]) or "(top level)"
            msg = err["msg"]
            if err["type"] == "extra_forbidden":
                allowed = ", ".join(sorted(_fields_at(model, err["loc"][:-1])))
                msg = f"unknown key (allowed: {allowed})"
            parts.append(f"{field}: {msg}")
        raise ConfigError(f"{source}: " + "; ".join(parts)) from None


def _fields_at(model: type[BaseModel], loc: tuple) -> list[str]:
    current: type[BaseModel] | None = model
    for key in loc:
        if current is None or isinstance(key, int):
            return []
        field = current.model_fields.get(str(key))
        if field is None:
            return []
        ann = field.annotation
        current = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
    return list(current.model_fields) if current is not None else []


def load_model(model: type[M], path: Path | str) -> M:
    return validate(model, load_yaml(path), str(path))


def load_catalogue(path: Path | str | None = None) -> Catalogue:
    return load_model(Catalogue, path or CONFIG_DIR / "objects.yaml")


def shipped_configs(kind: str) -> list[str]:
    """The names of the configs of one kind ("experiments", "tasks") shipped in the package."""
    return sorted(p.stem for p in (CONFIG_DIR / kind).glob("*.yaml"))


def resolve_config(name_or_path: Path | str, kind: str) -> Path:
    """A config file given by a shipped config's name (``paper``: ``afford/configs/<kind>/paper.yaml``,
    wherever afford is installed) or by a path. A bare word that is not a file in the working
    directory is a name; an unknown name, or a path to nothing, is a ConfigError listing the names."""
    text = str(name_or_path)
    path = Path(text).expanduser()
    shipped = shipped_configs(kind)
    names = f"shipped {kind} configs: {', '.join(shipped) or 'none'}"
    if path.exists():
        return path
    if path.parent == Path(".") and path.suffix == "" and text:
        candidate = CONFIG_DIR / kind / f"{text}.yaml"
        if candidate.is_file():
            return candidate
        raise ConfigError(f"no config named {text!r} ({names}; or give a path to a YAML file)")
    raise ConfigError(f"{path}: no such file ({names}, which may be given by name)")
