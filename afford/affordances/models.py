"""Affordance models as files: one KDE per (object type, action), and where the files live.

A model is two files in a models directory::

    TYPE.ACTION.npz    the successful parameter vectors, array ``successes`` of shape (n, d)
    TYPE.ACTION.json   type, action, parameter names and frame, attempts and successes,
                       bandwidth (factor, criterion, every candidate's score), seed, hashes, version

The KDE is refitted from the stored successes and bandwidth factor when the model is used, which
is deterministic, so the files hold no pickled object. Both files are byte-identical for the same
seed: the ``.npz`` is written with a fixed zip timestamp and the JSON with sorted keys.

Staleness. The JSON records ``catalogue_hash`` (``Catalogue.digest()``, for provenance), and the
two hashes that decide whether the model still describes the world: ``type_hash`` (that object
type's catalogue entry) and ``world_hash`` (the WorldConfig: reach, release noise, ...). Adding or
editing *another* object type therefore does not invalidate a model. When either hash differs,
:func:`load_models` raises a :class:`ModelError` naming the types, or with ``allow_stale=True``
logs a warning and loads them anyway.

Loading never imports pybullet; only learning does (lazily).
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
import math
import os
import re
import zipfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from enum import Enum
from functools import cached_property
from pathlib import Path

import numpy as np

from afford import __version__
from afford.affordances.kde import AffordanceKDE, BandwidthSelection, min_points, select_bandwidth
from afford.config import REPO_ROOT, Catalogue, ConfigError, WorldConfig

log = logging.getLogger(__name__)

FORMAT = "afford-affordance-model/1"
MODELS_ENV = "AFFORD_MODELS"
DEFAULT_ATTEMPTS = 400
CRITERIA = ("success", "loglik")
DEFAULT_CRITERION = "success"
DEFAULT_SELECT_TRIALS = 100
SUCCESS_MULTIPLIERS = (0.1, 0.2, 0.3, 0.5, 0.7, 1.0)  # fewer candidates: each costs simulation


class ModelError(ConfigError):
    """An affordance model file is missing, corrupt or stale."""


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _facing_from_heading(params: np.ndarray) -> np.ndarray:
    """(dx, dy, dyaw) -> (dx, dy, facing): the heading measured from the bearing to the object."""
    f = np.array(params, dtype=float, copy=True)
    f[:, 2] = _wrap(params[:, 2] - np.arctan2(-params[:, 1], -params[:, 0]))
    return f


def _heading_from_facing(features: np.ndarray) -> np.ndarray:
    p = np.array(features, dtype=float, copy=True)
    p[:, 2] = _wrap(features[:, 2] + np.arctan2(-features[:, 1], -features[:, 0]))
    return p


def _identity(x: np.ndarray) -> np.ndarray:
    return np.array(x, dtype=float, copy=True)


@dataclass(frozen=True)
class ActionSpace:
    """The parameters an action's model is learned over, and the frame they are expressed in.

    The KDE is fitted on `features`, an invertible re-expression of the parameters with unit
    Jacobian (so densities are unchanged); the files store the parameters themselves.
    """

    action: str
    params: tuple[str, ...]
    angular: tuple[bool, ...]
    frame: str
    features: tuple[str, ...]
    feature_map: str
    to_features: Callable[[np.ndarray], np.ndarray] = _identity
    from_features: Callable[[np.ndarray], np.ndarray] = _identity

    @property
    def dimension(self) -> int:
        return len(self.params)


SPACES: dict[str, ActionSpace] = {
    "pickup": ActionSpace(
        "pickup",
        ("dx", "dy", "dyaw"),
        (False, False, True),
        "agent pose (m, m, rad) in the planar frame of the object's pose: origin at its centre, "
        "x along its yaw",
        # The heading of a successful pickup follows the bearing to the object (it must be in view),
        # so the raw dyaw is spread over the whole circle and tied to (dx, dy). Measured from the
        # bearing it is one compact interval, which a Gaussian kernel fits far better: held-out
        # pickup success went from about 0.55 to 0.72 at the same bandwidth rule.
        ("dx", "dy", "facing"),
        "facing = wrap(dyaw - atan2(-dy, -dx)): heading relative to the bearing to the object",
        _facing_from_heading,
        _heading_from_facing,
    ),
    "drop": ActionSpace(
        "drop",
        ("dx", "dy", "dyaw", "dz"),
        (False, False, True, False),
        "agent pose (m, m, rad) in the planar frame of the pose the object came to rest at; "
        "dz = hand height - resting centre z (m)",
        ("dx", "dy", "dyaw", "dz"),
        "identity",
    ),
}
ACTIONS: tuple[str, ...] = tuple(SPACES)


class ModelStatus(Enum):
    POSSIBLE = "possible"
    IMPOSSIBLE = "impossible"  # too few successes (< d + 2) to fit: the action cannot be done


def _digest(obj) -> str:
    blob = json.dumps(obj, sort_keys=True).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def type_digest(catalogue: Catalogue, object_type: str) -> str:
    return _digest(catalogue.objects[object_type].model_dump(mode="json"))


def world_digest(world: WorldConfig) -> str:
    return _digest(world.model_dump(mode="json"))


@dataclass(frozen=True, eq=False)
class AffordanceModel:
    object_type: str
    action: str
    status: ModelStatus
    successes: np.ndarray  # (n, d) in SPACES[action]'s frame
    attempts: int
    bandwidth: BandwidthSelection | None
    seed: int
    catalogue_hash: str
    type_hash: str
    world_hash: str
    proposal: Mapping[str, object] = field(default_factory=dict)
    version: str = __version__

    @property
    def space(self) -> ActionSpace:
        return SPACES[self.action]

    @property
    def n_successes(self) -> int:
        return int(self.successes.shape[0])

    @property
    def success_rate(self) -> float:
        return self.n_successes / self.attempts if self.attempts else 0.0

    @property
    def possible(self) -> bool:
        return self.status is ModelStatus.POSSIBLE

    @cached_property
    def kde(self) -> AffordanceKDE:
        if not self.possible or self.bandwidth is None:
            raise ModelError(f"{self.object_type}.{self.action}: the action is impossible; no KDE")
        space = self.space
        return AffordanceKDE(space.to_features(self.successes), space.angular, self.bandwidth.factor)

    def sample(self, n: int, *, rng: np.random.Generator) -> np.ndarray:
        """n parameter vectors, shape (n, d), in the action's frame."""
        return self.space.from_features(self.kde.sample(n, rng=rng))

    def with_bandwidth(self, bandwidth: BandwidthSelection) -> AffordanceModel:
        return replace(self, bandwidth=bandwidth)


def fit_model(
    object_type: str,
    action: str,
    successes: np.ndarray,
    attempts: int,
    *,
    seed: int,
    catalogue: Catalogue,
    world: WorldConfig,
    proposal: Mapping[str, object] | None = None,
    scorer: Callable[[AffordanceModel], float] | None = None,
    scorer_name: str = "validation success rate",
    multipliers: Sequence[float] | None = None,
) -> AffordanceModel:
    """Fit the KDE of one (type, action) on its successful parameter vectors.

    The bandwidth is chosen by k-fold held-out log-likelihood, or, given `scorer` (a candidate
    model -> its measured success rate), by that rate; see ``kde.select_bandwidth``.
    """
    space = SPACES[action]
    successes = np.asarray(successes, dtype=float).reshape(-1, space.dimension)
    possible = successes.shape[0] >= min_points(space.dimension)
    model = AffordanceModel(
        object_type=object_type,
        action=action,
        status=ModelStatus.POSSIBLE if possible else ModelStatus.IMPOSSIBLE,
        successes=successes,
        attempts=int(attempts),
        bandwidth=None,
        seed=int(seed),
        catalogue_hash=catalogue.digest(),
        type_hash=type_digest(catalogue, object_type),
        world_hash=world_digest(world),
        proposal=dict(proposal or {}),
    )
    if not possible:
        return model
    kwargs = {} if multipliers is None else {"multipliers": tuple(multipliers)}
    if scorer is not None:
        def success(factor: float) -> float:
            trial = BandwidthSelection(factor, math.nan, math.nan, "candidate", (), ())
            return scorer(model.with_bandwidth(trial))

        kwargs.update(success=success, success_name=scorer_name)
    features = space.to_features(successes)
    return model.with_bandwidth(select_bandwidth(features, space.angular, **kwargs))


# ----------------------------------------------------------------------------- files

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
        "kde_features": list(space.features),
        "kde_feature_map": space.feature_map,
        "attempts": model.attempts,
        "successes": model.n_successes,
        "success_rate": round(model.success_rate, 6),
        "bandwidth": model.bandwidth.to_json() if model.bandwidth is not None else None,
        "seed": model.seed,
        "catalogue_hash": model.catalogue_hash,
        "type_hash": model.type_hash,
        "world_hash": model.world_hash,
        "proposal": dict(model.proposal),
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
        )
        n_expected = int(meta["successes"])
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
        if object_type not in catalogue.objects:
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


# ----------------------------------------------------------------------------- the default dir


def default_models_dir() -> Path:
    """Where models live unless `--models` says: ``$AFFORD_MODELS``; else, when afford runs from
    a source checkout, the checkout's ``models/``; else (an installed afford) the per-user cache
    ``${XDG_CACHE_HOME:-~/.cache}/afford/models``. Never inside site-packages."""
    env = os.environ.get(MODELS_ENV)
    if env:
        return Path(env).expanduser()
    pyproject = REPO_ROOT / "pyproject.toml"
    if pyproject.is_file() and 'name = "afford"' in pyproject.read_text(errors="replace"):
        return REPO_ROOT / "models"
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache) / "afford" / "models"


def missing_models(
    models_dir: Path, catalogue: Catalogue, world: WorldConfig | None = None
) -> list[tuple[str, str]]:
    """The (type, action) pairs of the catalogue whose model in `models_dir` is absent, unreadable
    or stale."""
    out = []
    for object_type in catalogue.objects:
        for action in ACTIONS:
            try:
                model = read_model(models_dir, object_type, action)
            except ModelError:
                out.append((object_type, action))
                continue
            if stale_reasons(model, catalogue, world):
                out.append((object_type, action))
    return out


def learn_models(
    catalogue: Catalogue,
    out: Path,
    *,
    types: Iterable[str] | None = None,
    actions: Iterable[str] = ACTIONS,
    attempts: int = DEFAULT_ATTEMPTS,
    seed: int = 0,
    world: WorldConfig | None = None,
    criterion: str = DEFAULT_CRITERION,
    select_trials: int = DEFAULT_SELECT_TRIALS,
    on_attempt: Callable[[], None] | None = None,
) -> list[AffordanceModel]:
    """Collect, fit and save the models of `types` (default: all) x `actions` into `out`.

    `criterion` chooses the bandwidth: "success" (default) by the learned sampler's success rate
    on `select_trials` simulated validation trials per candidate, "loglik" by k-fold held-out
    log-likelihood alone (both scores are stored either way when computed).
    """
    models = []
    for object_type in types if types is not None else catalogue.objects:
        for action in actions:
            models.append(
                learn_model(catalogue, object_type, action, attempts=attempts, seed=seed, world=world,
                            criterion=criterion, select_trials=select_trials, on_attempt=on_attempt)
            )
            save_model(models[-1], out)
    return models


def learn_model(
    catalogue: Catalogue,
    object_type: str,
    action: str,
    *,
    attempts: int,
    seed: int,
    world: WorldConfig | None = None,
    criterion: str = DEFAULT_CRITERION,
    select_trials: int = DEFAULT_SELECT_TRIALS,
    on_attempt: Callable[[], None] | None = None,
    collection=None,
) -> AffordanceModel:
    """Collect (unless `collection` is given) and fit one model, without saving it."""
    from afford.affordances.collection import collect  # pybullet: only when learning
    from afford.affordances.evaluation import success_scorer

    world = world or WorldConfig()
    if criterion not in CRITERIA:
        raise ValueError(f"unknown bandwidth criterion {criterion!r} (choose from: {', '.join(CRITERIA)})")
    data = collection if collection is not None else collect(
        catalogue, object_type, action, attempts, seed=seed, world=world, on_attempt=on_attempt
    )
    scorer = None
    if criterion == "success":
        scorer = success_scorer(catalogue, object_type, action, trials=select_trials, seed=seed, world=world)
    return fit_model(
        object_type, action, data.successes(), data.attempts, seed=seed, catalogue=catalogue,
        world=world, proposal=data.proposal, scorer=scorer,
        scorer_name=f"validation success rate ({select_trials} simulated trials per candidate)",
        multipliers=SUCCESS_MULTIPLIERS if scorer is not None else None,
    )


def ensure_models(
    models_dir: Path | None,
    *,
    console=None,
    attempts: int | None = None,
    seed: int = 0,
    catalogue: Catalogue | None = None,
    world: WorldConfig | None = None,
) -> Path:
    """The models directory to use.

    None means the default directory (``$AFFORD_MODELS`` or ``REPO_ROOT/models``), where models
    that are missing or stale are learned on first use, saying so on `console` (a rich Console)
    or in the log. A given directory must exist (ModelError otherwise, never a silent re-learn);
    its contents are checked by :func:`load_models`.
    """
    if models_dir is not None:
        models_dir = Path(models_dir)
        if not models_dir.is_dir():
            raise ModelError(f"models dir {models_dir} does not exist; run `afford learn --out {models_dir}`")
        return models_dir
    from afford.config import load_catalogue

    world = world or WorldConfig()
    catalogue = catalogue or load_catalogue()
    models_dir = default_models_dir()
    todo = missing_models(models_dir, catalogue, world)
    if todo:
        types = sorted({t for t, _ in todo}, key=list(catalogue.objects).index)
        n = attempts or DEFAULT_ATTEMPTS
        msg = (
            f"learning affordance models for {', '.join(types)} into {models_dir} "
            f"({n} attempts per action, seed {seed}); this happens once"
        )
        if console is not None:
            console.print(msg)
        else:
            log.warning(msg)
        learn_models(catalogue, models_dir, types=types, attempts=n, seed=seed, world=world)
    return models_dir
