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


class ObjectType(Strict):
    """A movable object type. `grip` is where the hand holds it, in the object's frame (metres from
    the box centre), like a Unity pivot in AI2-Thor. `size` is the full extent along x, y, z; for a
    cylinder x and y are its diameter."""

    shape: Literal["box", "cylinder"] = "box"
    size: Vec3
    mass: float = Field(gt=0)
    friction: float = Field(default=0.5, ge=0)
    restitution: float = Field(default=0.0, ge=0, le=1)
    grip: Vec3 = (0.0, 0.0, 0.0)
    color: RGBA = (0.8, 0.5, 0.2, 1.0)
    pickupable: bool = True

    @model_validator(mode="after")
    def _check(self) -> ObjectType:
        if min(self.size) <= 0:
            raise ValueError("size must be positive on every axis")
        if self.shape == "cylinder" and self.size[0] != self.size[1]:
            raise ValueError("a cylinder's size must have x == y (its diameter)")
        for g, s in zip(self.grip, self.size, strict=True):
            if abs(g) > s / 2 + 1e-9:
                raise ValueError("grip point must lie inside the object's box")
        return self

    @property
    def half_extents(self) -> Vec3:
        return (self.size[0] / 2, self.size[1] / 2, self.size[2] / 2)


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
    """The agent's body and the physics constants shared by every task."""

    room_size: float = Field(default=6.0, gt=1.0)
    wall_height: float = Field(default=1.0, gt=0)
    agent_radius: float = Field(default=0.2, gt=0)
    agent_height: float = Field(default=1.5, gt=0)
    eye_height: float = Field(default=1.5, gt=0)
    field_of_view_deg: float = Field(default=90.0, gt=0, le=360)
    visibility_range: float = Field(default=1.5, gt=0)
    hand_reach: float = Field(default=0.45, gt=0)
    default_hand_height: float = Field(default=0.9, gt=0)
    min_hand_height: float = Field(default=0.1, gt=0)
    max_hand_height: float = Field(default=1.4, gt=0)
    release_noise: float = Field(default=0.05, ge=0)
    time_step: float = Field(default=1.0 / 240.0, gt=0)
    max_settle_steps: int = Field(default=2000, gt=0)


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
