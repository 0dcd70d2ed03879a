"""Affordance models as files, and whether they still describe the world.

A model is two files in a models directory::

    TYPE.ACTION.npz    the successful parameter vectors, array ``successes`` of shape (n, d)
    TYPE.ACTION.json   type, action, parameter names and frame, attempts and successes,
                       bandwidth (factor, criterion, every candidate's score), seed, hashes, version

Both files are byte-identical for the same seed: the ``.npz`` is written with a fixed zip
timestamp and the JSON with sorted keys.

Staleness. The JSON records ``catalogue_hash`` (``Catalogue.digest()``, for provenance), and the
two hashes that decide whether the model still describes the world: ``type_hash`` (that object
type's catalogue entry) and ``world_hash`` (the WorldConfig: reach, release noise, ...). Adding or
editing *another* object type therefore does not invalidate a model. When either hash differs,
:func:`load_models` raises a :class:`ModelError` naming the types, or with ``allow_stale=True``
logs a warning and loads them anyway.

Loading never imports pybullet.
"""

from __future__ import annotations

import io
import json
import logging
import math
import re
import zipfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from afford.actions.drop import OBJECT_FEATURE_MAP, OBJECT_FEATURES
from afford.affordances.careful import HeldOffset
from afford.affordances.classifier import SuccessClassifier
from afford.affordances.kde import BandwidthSelection, min_points
from afford.affordances.model import (
    AffordanceModel,
    ModelError,
    ModelStatus,
    ModeSelection,
    type_digest,
    world_digest,
)
from afford.affordances.spaces import SPACES, legacy_rule, success_rule
from afford.config import Catalogue, WorldConfig

log = logging.getLogger(__name__)

FORMAT = "afford-affordance-model/1"
_NAME = re.compile(r"^(?P<type>[^.]+)\.(?P<action>[^.]+)\.json$")
_FIXED_DATE = (1980, 1, 1, 0, 0, 0)


def model_paths(models_dir: Path, object_type: str, action: str) -> tuple[Path, Path]:
    stem = f"{object_type}.{action}"
    return models_dir / f"{stem}.npz", models_dir / f"{stem}.json"


def _write_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """Like np.savez, but with a fixed timestamp so the same arrays give the same bytes."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_STORED) as zf:
        for key in sorted(arrays):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.ascontiguousarray(arrays[key]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=_FIXED_DATE)
            info.external_attr = 0o644 << 16
            zf.writestr(info, buf.getvalue())


def _metadata(model: AffordanceModel) -> dict:
    space = model.space
    return {
        "format": FORMAT,
        "object_type": model.object_type,
        "action": model.action,
        "status": model.status.value,
        "parameters": list(space.params),
        "angular": list(space.angular),
        "frame": space.frame,
        "kde_features": list(OBJECT_FEATURES if model.held_offset is not None else space.features),
        "kde_feature_map": OBJECT_FEATURE_MAP if model.held_offset is not None else space.feature_map,
        "held_offset": (None if model.held_offset is None else
                        {"centre": [float(v) for v in model.held_offset.centre],
                         "yaw": float(model.held_offset.yaw)}),
        "attempts": model.attempts,
        "successes": model.n_successes,
        "success_rate": round(model.success_rate, 6),
        "bandwidth": model.bandwidth.to_json() if model.bandwidth is not None else None,
        "seed": model.seed,
        "catalogue_hash": model.catalogue_hash,
        "type_hash": model.type_hash,
        "world_hash": model.world_hash,
        "proposal": dict(model.proposal),
        "budget": {k: int(v) for k, v in sorted(model.budget.items())},
        "interactions": model.interactions,
        "refinement": model.refinement,
        "collection_successes": model.collection_successes,
        "sharpen": model.sharpen,
        "mode": model.mode.to_json() if model.mode is not None else None,
        "success_rule": model.success_rule,
        "ranker": model.ranker,
        "classifier": model.classifier.to_json() if model.classifier is not None else None,
        "afford_version": model.version,
        "data_file": model_paths(Path("."), model.object_type, model.action)[0].name,
    }


def save_model(model: AffordanceModel, models_dir: Path) -> tuple[Path, Path]:
    models_dir = Path(models_dir)
    models_dir.mkdir(parents=True, exist_ok=True)
    npz, meta = model_paths(models_dir, model.object_type, model.action)
    _write_npz(npz, {"successes": model.successes.astype(np.float64)})
    meta.write_text(json.dumps(_metadata(model), sort_keys=True, indent=2) + "\n")
    return npz, meta


def read_model(models_dir: Path, object_type: str, action: str) -> AffordanceModel:
    """Read one model's two files; any problem is a one-line ModelError naming the file."""
    npz, meta_path = model_paths(Path(models_dir), object_type, action)
    for p in (meta_path, npz):
        if not p.is_file():
            raise ModelError(f"{p}: model file missing; re-run `afford learn --out {models_dir}`")
    try:
        meta = json.loads(meta_path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ModelError(f"{meta_path}: corrupt model metadata ({exc})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise ModelError(f"{meta_path}: not an afford model file (expected format {FORMAT})")
    try:
        if (meta["object_type"], meta["action"]) != (object_type, action):
            raise ModelError(
                f"{meta_path}: holds {meta['object_type']}.{meta['action']}, "
                f"not {object_type}.{action}"
            )
        if action not in SPACES or list(SPACES[action].params) != meta["parameters"]:
            raise ModelError(f"{meta_path}: unknown action or parameters {meta['parameters']}")
        feature_map = meta.get("kde_feature_map", SPACES[action].feature_map)
        offset = meta.get("held_offset")
        expected = OBJECT_FEATURE_MAP if offset is not None else SPACES[action].feature_map
        if feature_map != expected or (offset is not None and action != "drop"):
            raise ModelError(
                f"{meta_path}: learned with the KDE over {feature_map!r}, not "
                f"{expected!r}; re-run `afford learn --out {models_dir}`"
            )
        rule = str(meta.get("success_rule", legacy_rule(action)))
        if rule != success_rule(action):
            raise ModelError(
                f"{meta_path}: learned with success rule {rule!r}, not {success_rule(action)!r} "
                f"(its data means something else now); re-run `afford learn --out {models_dir}`"
            )
        status = ModelStatus(meta["status"])
        bandwidth = (
            BandwidthSelection.from_json(meta["bandwidth"]) if meta["bandwidth"] is not None else None
        )
        fields = dict(
            attempts=int(meta["attempts"]),
            seed=int(meta["seed"]),
            catalogue_hash=str(meta["catalogue_hash"]),
            type_hash=str(meta["type_hash"]),
            world_hash=str(meta["world_hash"]),
            proposal=dict(meta["proposal"]),
            version=str(meta["afford_version"]),
            budget={str(k): int(v) for k, v in meta.get("budget", {}).items()},
            refinement=str(meta.get("refinement", "none")),
            sharpen=int(meta.get("sharpen", 1)),
            ranker=str(meta.get("ranker", "density")),
            classifier=(None if meta.get("classifier") is None
                        else SuccessClassifier.from_json(meta["classifier"])),
            success_rule=rule,
            held_offset=(None if offset is None else
                         HeldOffset(tuple(float(v) for v in offset["centre"]), float(offset["yaw"]))),
            collection_successes=(None if meta.get("collection_successes") is None
                                  else int(meta["collection_successes"])),
            # A file from before the fourth pass has no "mode": its draws were used as drawn.
            mode=None if meta.get("mode") is None else ModeSelection.from_json(meta["mode"]),
        )
        n_expected = int(meta["successes"])
        if fields["ranker"] not in ("density", "classifier"):
            raise ModelError(f"{meta_path}: unknown ranker {fields['ranker']!r}")
    except (KeyError, TypeError, ValueError) as exc:
        if isinstance(exc, ModelError):
            raise
        raise ModelError(f"{meta_path}: malformed model metadata ({type(exc).__name__}: {exc})") from None
    try:
        with np.load(npz, allow_pickle=False) as data:
            successes = np.array(data["successes"], dtype=float)
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as exc:
        raise ModelError(f"{npz}: corrupt model data ({type(exc).__name__}: {exc})") from None
    d = SPACES[action].dimension
    if successes.ndim != 2 or successes.shape != (n_expected, d) or not np.all(np.isfinite(successes)):
        raise ModelError(
            f"{npz}: expected {n_expected} finite rows of {d} parameters, got shape {successes.shape}"
        )
    if status is ModelStatus.POSSIBLE and (bandwidth is None or n_expected < min_points(d)):
        raise ModelError(f"{meta_path}: a possible model needs a bandwidth and >= {min_points(d)} points")
    if bandwidth is not None and not (math.isfinite(bandwidth.factor) and bandwidth.factor > 0):
        raise ModelError(f"{meta_path}: bandwidth factor must be positive, got {bandwidth.factor}")
    return AffordanceModel(object_type, action, status, successes, bandwidth=bandwidth, **fields)


def model_keys(models_dir: Path) -> list[tuple[str, str]]:
    """The (type, action) pairs that have metadata files in `models_dir`, sorted."""
    keys = []
    for p in sorted(Path(models_dir).glob("*.json")):
        m = _NAME.match(p.name)
        if m and m["action"] in SPACES:
            keys.append((m["type"], m["action"]))
    return keys


def stale_reasons(model: AffordanceModel, catalogue: Catalogue, world: WorldConfig | None) -> list[str]:
    reasons = []
    if model.type_hash != type_digest(catalogue, model.object_type):
        reasons.append(f"the catalogue entry of {model.object_type!r} changed")
    if world is not None and model.world_hash != world_digest(world):
        reasons.append("the world config changed")
    return reasons


def load_models(
    models_dir: Path,
    catalogue: Catalogue,
    *,
    world: WorldConfig | None = None,
    allow_stale: bool = False,
) -> dict[tuple[str, str], AffordanceModel]:
    """Every model in `models_dir` for a type the catalogue has, keyed by (type, action).

    Raises ModelError when the directory is missing or holds no model, when a file is corrupt,
    and (unless `allow_stale`) when a model was learned for a different catalogue entry or world
    config (`world` None skips the world check).
    """
    models_dir = Path(models_dir)
    if not models_dir.is_dir():
        raise ModelError(f"models dir {models_dir} does not exist; run `afford learn --out {models_dir}`")
    keys = model_keys(models_dir)
    if not keys:
        raise ModelError(f"models dir {models_dir} holds no affordance model; run `afford learn --out {models_dir}`")
    models: dict[tuple[str, str], AffordanceModel] = {}
    stale: dict[str, list[str]] = {}
    for object_type, action in keys:
        if object_type not in catalogue.objects and object_type not in catalogue.cabinets:
            log.warning("%s: model for %r, which the catalogue does not have; ignored", models_dir, object_type)
            continue
        model = read_model(models_dir, object_type, action)
        reasons = stale_reasons(model, catalogue, world)
        if reasons:
            stale.setdefault(object_type, []).extend(r for r in reasons if r not in stale.get(object_type, []))
        models[(object_type, action)] = model
    if stale:
        detail = "; ".join(f"{t} ({', '.join(r)})" for t, r in sorted(stale.items()))
        msg = f"{models_dir}: stale models for {detail}; re-run `afford learn --out {models_dir}`"
        if not allow_stale:
            raise ModelError(msg)
        log.warning("%s (loaded anyway: allow_stale)", msg)
    return models
