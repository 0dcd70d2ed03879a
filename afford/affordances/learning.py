"""Learning the affordance models: collect, fit, save; and the default models directory, where
missing or stale models are learned on first use.

Only learning imports pybullet (lazily, through collection and evaluation).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterable
from dataclasses import replace
from pathlib import Path

import numpy as np

from afford.actions import subjects
from afford.actions.drop import HEIGHT_SPANS
from afford.affordances.classifier import fit_classifier
from afford.affordances.files import read_model, save_model, stale_reasons
from afford.affordances.kde import min_points, scott_factor
from afford.affordances.model import AffordanceModel, ModelError, ModeSelection, fit_model
from afford.affordances.spaces import ACTIONS
from afford.config import REPO_ROOT, Catalogue, WorldConfig

log = logging.getLogger(__name__)

MODELS_ENV = "AFFORD_MODELS"
DEFAULT_ATTEMPTS = 400
CRITERIA = ("success", "loglik")
DEFAULT_CRITERION = "success"
DEFAULT_SELECT_TRIALS = 50  # per candidate; 6 bandwidths + 3 mean-shift kernels: 450 trials
DEFAULT_ENOUGH = 150
"""A collection stops once this many attempts succeeded: a 4-D KDE's bandwidth hardly changes
beyond (Scott's factor n^(-1/8): 150 -> 400 points shrinks it by 12%), and easy types (every
drop of a brick lands upright) would otherwise spend all their attempts re-learning the same
density. The attempts made are what the model's budget counts."""
SUCCESS_MULTIPLIERS = (0.1, 0.2, 0.3, 0.5, 0.7, 1.0)  # fewer candidates: each costs simulation
REFINEMENTS = ("none", "elite", "union")
"""What the final KDE is fitted on, once the bandwidth is chosen by validation success:
"none": the collection's successes (the paper's model); "elite": the parameters of the validation
trials that succeeded (drawn from the candidate models and judged by the held-out rule, so they
are successes at what the planner asks, not at landing anywhere); "union": both."""
DEFAULT_RANK = False  # the classifier ranking measured worse than density held out (docs/learning.md)
DROP_FRAMES = ("hand", "object")
DEFAULT_DROP_FRAME = "object"
"""The drop KDE's features: "hand" (the hand point in the target's frame) or "object" (where the
held object is at release, through the perceived held offset; AffordanceModel.held_offset).
"object" measured >= "hand" held out (n = 300, on-target rule): icebox 0.77 -> 0.85 (careful
0.84), plank 0.89 / 0.88, slab 0.92 / 0.92, cube 0.73 / 0.73 (docs/learning.md, third pass)."""
DEFAULT_DROP_HEIGHTS = "chosen"
"""The drop collection's hand heights (afford.actions.drop.HEIGHT_SPANS). "chosen" (default,
sixth pass): a counted probe of 4 bands x 50 drops per type (budget "heights", at most 200
trials: a band that can no longer win stops, collection.DEFAULT_PROBE_STOP) picks the band whose
landings are most concentrated, ties going to the old "object" collection
(afford.affordances.collection.probe_heights). Measured held out (docs/learning.md, sixth pass,
n = 300, all 18 types): it picks 0.85-0.95 m for the tall box alone, 0.65 -> 0.87 (careful 0.65),
and the old collection, hence the same model and rate, for the other 17. "object" (the first five
passes': every default-world drop released at 0.75 m) is kept as an option, and "lowest" (up to
DROP_SPAN above the lowest release, fifth pass: tall box 0.63 -> 0.95 and cube 0.90 -> 0.95, but
plank 0.93 -> 0.88, crate 0.91 -> 0.86, random_000 0.96 -> 0.88, jenga 0.18 -> 0.09)."""
DEFAULT_ATTEMPT_RANK = 8
"""k of the attempts-classifier ranking (attempt_ranked) for the actions of ATTEMPT_RANK_ACTIONS;
0: off (the densest of SHARPEN_CANDIDATES, the first four passes'). Measured held out (pickup,
seed 0, n = 300 per type, docs/learning.md, fifth pass): the densest of 32 succeeded on 288-300 of
300 (icebox 288, lego 295: below careful's 300 beyond the intervals), the ranking at k = 8 and
k = 32 on 300 of 300 on all 18 types; k = 8 draws fewer. It costs no trial."""
ATTEMPT_RANK_ACTIONS = ("pickup",)
"""The actions whose collection has failures to learn an edge from (a drop collection under the
on-target rule fails only when the world refuses the release)."""
DEFAULT_CORE = 0.0
"""Fraction of the collection's successes, the lowest in density, left out before fitting
(fit_model's `core`); 0 keeps them all. 0.1 and 0.2 measured (docs/learning.md, "Option measured:
robust core")."""
DEFAULT_REFINEMENT = "none"  # "elite" and "union" measured no better held out (docs/learning.md)
SHARPEN_CANDIDATES = (32,)
"""Sharpening candidates (each sample the densest of k KDE draws). With more than one, the choice
is made after the bandwidth by validation success on fresh trials (stream "sharpen", counted in
the budget as "sharpen"); with one, it is used and costs no trial. k = 32 was chosen by held-out
measurement (docs/learning.md: densest of 32 >= densest of 8 >= plain KDE on every type measured),
so the default spends no trial choosing it."""
CLASSIFIER_CANDIDATES = (8,)
"""Ranking candidates: each sample the most likely to succeed of k KDE draws, by a success
classifier fitted on the bandwidth selection's labelled trials (afford.affordances.classifier);
measured on the same "sharpen" trials as the sharpening candidates, and chosen only if it beats
them there. Off by default (DEFAULT_RANK): held out it lost to the densest draw."""

MODE_CANDIDATES = (0.0, 1.0, 2.0)
"""Mean-shift kernels tried for a model's draws (multiples of Scott's factor for its points; 0:
draws used as drawn, the third pass's model), chosen after the sharpening by validation success
on fresh trials (stream "mode", `select_trials` each, counted in the budget as "mode"); ties go
to the larger kernel (MODE_TIES). Why: careful drops the object's centre straight over the target, so
its landings scatter by the release noise once; a draw from the density of past landings scatters
by it twice (once in the data, once when executed). Moving the draw to the density's mode takes
the first out; the kernel decides how local the mode is (a wide one merges the two ways a jenga
block falls into a pose between them, so it is chosen, not fixed). NO_MODE = (0.0,) is the old
model, which spends no trial."""
MODE_TIES = "larger"
"""Which of equally successful mean-shift kernels is chosen: "larger" (the default since
2026-12-20) or "earlier" (the smallest, as before). Why "larger": the reason for the stage (a draw
from past landings carries one release's noise, and executing it adds a second) holds whatever
the validation says, so equal validation is no evidence against the shift. Changed after seeing a
result: with the KDE's constant component held constant (kde.py) the soccer ball's three kernels
tied at 44 of 50 validation drops, "earlier" chose 0, and held out it fell to 0.70 against 0.85
for kernel 2 (docs/learning.md, seventh pass, reports both)."""
NO_MODE = (0.0,)
MODE_ACTIONS = ("drop",)
"""The actions whose models get the mean-shift stage: a drop's landing is what the release noise
scatters twice. A pickup's success is a region the agent stands in, not a scattered outcome, and
its learned models already match careful (0.96-1.00, third pass); its trials are cheap, so the
stage's cost there is the sharpened draws' densities (7.9 s of CPU per pickup model measured
under load, for validation rates of 0.94-1.00 at every candidate)."""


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
    for object_type in [*catalogue.objects, *catalogue.cabinets]:
        for action in ACTIONS:
            if object_type not in subjects(catalogue, action):  # open/close: cabinet types only
                continue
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
    enough: int | None = DEFAULT_ENOUGH,
    jobs: int = 1,
    on_attempt: Callable[[], None] | None = None,
    on_stage: Callable[[str, str, str], None] | None = None,
    on_model: Callable[[AffordanceModel], None] | None = None,
    collections: dict | None = None,
    drop_heights: str = DEFAULT_DROP_HEIGHTS,
    attempt_rank: int = DEFAULT_ATTEMPT_RANK,
    probe_stop: str | None = None,
) -> list[AffordanceModel]:
    """Collect, fit and save the models of `types` (default: all) x `actions` into `out`.

    `criterion` chooses the bandwidth: "success" (default) by the learned sampler's success rate
    on `select_trials` simulated validation trials per candidate, "loglik" by k-fold held-out
    log-likelihood alone (both scores are stored either way when computed). A collection stops
    once `enough` attempts succeeded (None: all `attempts` are made).

    `jobs` > 1 learns the types in that many worker processes. Every type draws from its own
    seeded streams (afford.seeding), so the models, and their files, are the same bytes whatever
    `jobs` is; models are saved, and reported, in the order of `types` x `actions`.

    Progress: `on_attempt()` after every collection attempt (in this process only: not with
    `jobs` > 1), `on_stage(type, action, stage)` as each model's "collecting" and "fitting" begin
    (with `jobs` > 1: "learning" as each type is submitted), `on_model(model)` once it is saved.
    `collections`, if given, receives each (type, action)'s Collection (for a generic model).
    `probe_stop` (collection.PROBE_STOPS; None: its default) is how the "chosen" heights' probe
    spends its drops.
    """
    types = list(types if types is not None else [*catalogue.objects, *catalogue.cabinets])
    actions = tuple(actions)
    job = dict(attempts=attempts, seed=seed, world=world or WorldConfig(), criterion=criterion,
               select_trials=select_trials, enough=enough, drop_heights=drop_heights,
               attempt_rank=attempt_rank, probe_stop=probe_stop)
    if jobs < 1:
        raise ValueError(f"jobs must be positive, got {jobs}")
    results = (_learned_types_in_pool(catalogue, types, actions, job, jobs, on_stage) if jobs > 1
               and len(types) > 1 else
               (_learn_type(catalogue, t, actions, on_attempt=on_attempt, on_stage=on_stage, **job)
                for t in types))
    models = []
    for learned in results:
        for model, data in learned:
            if collections is not None:
                collections[(model.object_type, model.action)] = data
            save_model(model, out)
            models.append(model)
            if on_model is not None:
                on_model(model)
    return models


def _learned_types_in_pool(catalogue, types, actions, job, jobs, on_stage):
    """Each type's [(model, collection)] from a pool of `jobs` processes, in the order of `types`.
    The unit of work is one (type, action), not one type: a type's pickup and drop cost very
    different amounts of physics, so smaller units leave less of a tail to one worker. Measured on
    the default catalogue, 2 cores: 62 s wall with types, 60 s with (type, action) (within noise;
    the models are the same bytes either way)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
    with ProcessPoolExecutor(max_workers=min(jobs, len(types) * len(actions)),
                             mp_context=mp.get_context(method)) as pool:
        futures = []
        for t in types:
            if on_stage is not None:
                on_stage(t, ",".join(actions), "learning")
            futures.append([pool.submit(_learn_type, catalogue, t, (a,), **job) for a in actions])
        for per_action in futures:
            yield [learned for future in per_action for learned in future.result()]


def _learn_type(catalogue, object_type, actions, *, attempts, seed, world, criterion, select_trials,
                enough, drop_heights=DEFAULT_DROP_HEIGHTS, attempt_rank=DEFAULT_ATTEMPT_RANK,
                probe_stop=None, on_attempt=None, on_stage=None) -> list:
    """[(model, collection)] of one type, for each action (a worker's unit of work)."""
    from afford.affordances.collection import collect  # pybullet: learning only

    out = []
    for action in actions:
        if object_type not in subjects(catalogue, action):  # open/close: cabinet types only
            continue
        if on_stage is not None:
            on_stage(object_type, action, "collecting")
        data = collect(catalogue, object_type, action, attempts, seed=seed, world=world,
                       on_attempt=on_attempt, enough=enough,
                       part=_part(action, drop_heights, catalogue, object_type, seed, world, probe_stop))
        if on_stage is not None:
            on_stage(object_type, action, "fitting")
        model = learn_model(catalogue, object_type, action, attempts=data.attempts, seed=seed,
                            world=world, criterion=criterion, select_trials=select_trials,
                            collection=data, drop_heights=drop_heights, attempt_rank=attempt_rank)
        out.append((model, data))
    return out


def _part(action, drop_heights, catalogue, object_type, seed, world, probe_stop=None):
    """The collection's learning part (collection.collection_part)."""
    from afford.affordances.collection import collection_part  # pybullet: learning only

    return collection_part(action, drop_heights, catalogue=catalogue, object_type=object_type,
                           seed=seed, world=world, probe_stop=probe_stop)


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
    refine: str = DEFAULT_REFINEMENT,
    rank: bool = DEFAULT_RANK,
    drop_frame: str = DEFAULT_DROP_FRAME,
    core: float = DEFAULT_CORE,
    mode_candidates: Iterable[float] = MODE_CANDIDATES,
    drop_heights: str = DEFAULT_DROP_HEIGHTS,
    attempt_rank: int = DEFAULT_ATTEMPT_RANK,
    probe_stop: str | None = None,
) -> AffordanceModel:
    """Collect (unless `collection` is given) and fit one model, without saving it.

    The model's `budget` counts every simulated trial: the collection's attempts, the
    validation trials of the bandwidth selection (which refinement reuses at no extra cost) and
    those of the sharpening and mean-shift choices (`mode_candidates`, see MODE_CANDIDATES)."""
    from afford.affordances.collection import collect, probe_budget  # pybullet: learning only
    from afford.affordances.evaluation import success_scorer

    world = world or WorldConfig()
    if criterion not in CRITERIA:
        raise ValueError(f"unknown bandwidth criterion {criterion!r} (choose from: {', '.join(CRITERIA)})")
    if drop_frame not in DROP_FRAMES:
        raise ValueError(f"unknown drop frame {drop_frame!r} (choose from: {', '.join(DROP_FRAMES)})")
    if refine not in REFINEMENTS:
        raise ValueError(f"unknown refinement {refine!r} (choose from: {', '.join(REFINEMENTS)})")
    if drop_heights not in HEIGHT_SPANS:
        raise ValueError(f"unknown drop heights {drop_heights!r} (choose from: {', '.join(HEIGHT_SPANS)})")
    data = collection if collection is not None else collect(
        catalogue, object_type, action, attempts, seed=seed, world=world, on_attempt=on_attempt,
        part=_part(action, drop_heights, catalogue, object_type, seed, world, probe_stop),
    )
    scorer = None
    if criterion == "success":
        scorer = success_scorer(catalogue, object_type, action, trials=select_trials, seed=seed, world=world)
    model = fit_model(
        object_type, action, data.successes(), data.attempts, seed=seed, catalogue=catalogue,
        world=world, proposal=data.proposal, scorer=scorer,
        scorer_name=f"validation success rate ({select_trials} simulated trials per candidate)",
        multipliers=SUCCESS_MULTIPLIERS if scorer is not None else None,
        held_offset=data.held_offset if drop_frame == "object" else None, core=core,
    ).with_budget(**probe_budget(data))
    if scorer is None:
        return model
    model = model.with_budget(selection=scorer.simulated)
    model = refined(model, scorer.successful_draws(), refine)
    if rank and model.possible:
        model = replace(model, classifier=fit_classifier(*scorer.labelled(), model.space.angular))
    model = sharpened(model, catalogue, select_trials=select_trials, seed=seed, world=world,
                      ranked=CLASSIFIER_CANDIDATES if rank else ())
    if action in ATTEMPT_RANK_ACTIONS:
        model = attempt_ranked(model, data, attempt_rank)
    return moded(model, catalogue, select_trials=select_trials, seed=seed, world=world,
                 candidates=mode_candidates if action in MODE_ACTIONS else NO_MODE)


def attempts_classifier(model: AffordanceModel, data):
    """The success classifier :func:`attempt_ranked` ranks by: fitted on `data`'s attempts that
    defined parameters, failures included (None when it cannot be fitted)."""
    tried = np.all(np.isfinite(data.params), axis=1)
    return fit_classifier(data.params[tried], data.success[tried], model.space.angular)


def attempt_ranked(model: AffordanceModel, data, k: int, classifier=None) -> AffordanceModel:
    """`model` drawing the most likely to succeed of `k` KDE draws by a success classifier
    fitted on its collection's attempts, failures included (`data`: a Collection; 0: `model`
    unchanged). It costs no trial: the attempts were made to collect. Why: a density of
    successes puts as many draws next to the edge of the success region as inside it, and a
    pickup succeeds in a region with hard edges (range, field of view), so the KDE's spread
    carries some of the draws made at its edge out of it; the attempts' failures mark the edge.
    `classifier`: :func:`attempts_classifier`'s, when the caller has it already (a benchmark that
    also measures it apart); None fits it here."""
    if k <= 0 or not model.possible:
        return model
    if classifier is None:
        classifier = attempts_classifier(model, data)
    if classifier is None:
        return model
    return replace(model, sharpen=int(k), ranker="classifier", classifier=classifier)


def moded(model: AffordanceModel, catalogue: Catalogue, *, select_trials: int, seed: int,
          world: WorldConfig, candidates: Iterable[float] = MODE_CANDIDATES,
          part=None, ties: str = MODE_TIES) -> AffordanceModel:
    """`model` with the mean-shift kernel of `candidates` (multiples of Scott's factor for its
    points, 0: none; AffordanceModel.mode) that succeeds most often on `select_trials` validation
    trials (stream "mode", disjoint from selection, sharpening and evaluation; the same trials
    for every candidate; ties go to the larger kernel, or with `ties="earlier"` to the earlier
    candidate). Every trial is added to the budget as "mode".
    With the single candidate 0 (NO_MODE) it returns `model` unchanged, at no trial."""
    from afford.affordances.evaluation import SuccessScorer

    candidates = tuple(float(m) for m in candidates)
    if not model.possible or candidates == NO_MODE:
        return model
    scott = scott_factor(model.n_successes, model.space.dimension)

    def with_mode(m: float, scores=(), trials=0) -> AffordanceModel:
        return replace(model, mode=ModeSelection(m, m * scott, candidates, tuple(scores), trials))

    if len(candidates) == 1:  # nothing to choose: no trial
        return with_mode(candidates[0])
    scorer = SuccessScorer(catalogue, model.object_type, model.action, trials=select_trials,
                           seed=seed, world=world, purpose="mode", part=part)
    if ties not in ("larger", "earlier"):
        raise ValueError(f"unknown mode ties {ties!r} (choose from: larger, earlier)")
    rates = [scorer(with_mode(m)) for m in candidates]
    tied = [m for m, r in zip(candidates, rates, strict=True) if r == max(rates)]
    best = max(tied) if ties == "larger" else tied[0]
    return with_mode(best, rates, select_trials).with_budget(mode=scorer.simulated)


def sharpened(model: AffordanceModel, catalogue: Catalogue, *, select_trials: int, seed: int,
              world: WorldConfig, candidates: Iterable[int] = SHARPEN_CANDIDATES,
              ranked: Iterable[int] = ()) -> AffordanceModel:
    """`model` with the sharpening of `candidates` (densest of k draws), or the ranking of `ranked`
    (most likely of k draws by `model.classifier`, if it has one), that succeeds most often on
    `select_trials` validation trials (stream "sharpen", disjoint from selection and evaluation;
    ties go to the earlier candidate: density before classifier, smaller k first). Every trial is
    added to the budget. A model whose ranking is not chosen keeps no classifier."""
    from afford.affordances.evaluation import SuccessScorer

    options = [(int(k), "density") for k in candidates]
    if model.classifier is not None:
        options += [(int(k), "classifier") for k in ranked]
    if not model.possible:
        return model
    if len(options) == 1:  # nothing to choose: no trial
        k, ranker = options[0]
        return replace(model, sharpen=k, ranker=ranker,
                       classifier=model.classifier if ranker == "classifier" else None)
    scorer = SuccessScorer(catalogue, model.object_type, model.action, trials=select_trials,
                           seed=seed, world=world, purpose="sharpen")
    rates = [scorer(replace(model, sharpen=k, ranker=r)) for k, r in options]
    k, ranker = options[int(np.argmax(rates))]  # argmax: the first of equal rates
    chosen = replace(model, sharpen=k, ranker=ranker,
                     classifier=model.classifier if ranker == "classifier" else None)
    return chosen.with_budget(sharpen=scorer.simulated)


def refined(model: AffordanceModel, elite: np.ndarray, refine: str) -> AffordanceModel:
    """`model` refitted on its validation trials' successes (`elite`), alone or with its own
    successes, at its chosen multiplier of Scott's factor for the new number of points. A model
    that is impossible, or an elite too small to fit, is returned unchanged."""
    if refine == "none" or not model.possible or model.bandwidth is None:
        return model
    points = elite if refine == "elite" else np.concatenate([model.successes, elite])
    d = model.space.dimension
    if points.shape[0] < min_points(d):
        return model
    bw = model.bandwidth
    scott = scott_factor(points.shape[0], d)
    bandwidth = replace(bw, factor=bw.multiplier * scott, scott_factor=scott,
                        criterion=f"{bw.criterion}; refit on {refine} ({points.shape[0]} points)")
    return replace(model, successes=np.array(points, dtype=float), bandwidth=bandwidth,
                   refinement=refine, collection_successes=model.n_successes)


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

    None means the default directory (see :func:`default_models_dir`), where models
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
        types = sorted({t for t, _ in todo}, key=[*catalogue.objects, *catalogue.cabinets].index)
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


def perceived_type(catalogue: Catalogue, object_type: str, world: WorldConfig):
    """The ObjectState of `object_type` resting alone in the learning room, as perceived."""
    from afford.actions.room import OBJECT, empty_room
    from afford.seeding import Stream, rng
    from afford.sim import World  # pybullet: only when learning

    spec = empty_room(catalogue, object_type, world)
    with World(spec, catalogue, world, rng=rng(Stream.COLLECTION, 0, object_type, "any", "perceive")) as w:
        return w.perceive().object(OBJECT)


def learn_generic(
    catalogue: Catalogue,
    out: Path | None,
    *,
    types: Iterable[str] | None = None,
    actions: Iterable[str] = ACTIONS,
    attempts: int = DEFAULT_ATTEMPTS,
    seed: int = 0,
    world: WorldConfig | None = None,
    on_attempt: Callable[[], None] | None = None,
    collections: dict | None = None,
    drop_heights: str = DEFAULT_DROP_HEIGHTS,
) -> dict:
    """Fit one generic model per action over `types` (afford.affordances.generic) and save them
    in `out`/generic/ (None: do not save). `collections` ((type, action) -> Collection) reuses
    data already collected; a type missing there is collected as `learn_models` collects it (the
    drop at `drop_heights`). Its budget is every trial behind its training data: the types'
    collection attempts ("collection") and the height probes that chose their drop heights
    ("heights", probe_budget: ~200 trials a probed type), reused collections' included."""
    from afford.affordances.collection import collect, collection_part, probe_budget
    from afford.affordances.generic import fit_generic, perceived_features, save_generic

    world = world or WorldConfig()
    types = [t for t in (types if types is not None else catalogue.objects) if t in catalogue.objects]
    actions = [a for a in actions if subjects(catalogue, a) == tuple(catalogue.objects)]  # not open/close
    features = {t: perceived_features(perceived_type(catalogue, t, world)) for t in types}
    models = {}
    for action in actions:
        per_type, spent = {}, {"collection": 0}
        for t in types:
            data = (collections or {}).get((t, action))
            if data is None:
                data = collect(catalogue, t, action, attempts, seed=seed, world=world,
                               on_attempt=on_attempt, enough=DEFAULT_ENOUGH,
                               part=collection_part(action, drop_heights, catalogue=catalogue,
                                                    object_type=t, seed=seed, world=world))
            per_type[t] = (features[t], data.successes())
            spent["collection"] += data.attempts
            for key, n in probe_budget(data).items():
                spent[key] = spent.get(key, 0) + n
        model = fit_generic(action, per_type, seed=seed, budget=spent)
        if out is not None:
            save_generic(model, out)
        models[action] = model
    return models
