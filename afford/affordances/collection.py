"""Data collection: each object type alone in an empty room, trying each action at random.

Per attempt the action's learning part (afford/actions/<action>.py, found through
``actions.AFFORDANCES``) puts the object and the agent at random, draws the action's parameters
from a broad proposal, executes the action in physics, and returns the parameters (in the object's
own planar frame, see the action's ``space``) and the outcome.

Seeding: each (seed, type, action, purpose) gets its own generator, the ``collection`` stream of
:mod:`afford.seeding`, with stable keys hashed from the names, so a type's data does not depend on
which other types are learned alongside it. That generator spawns the World's (release noise) and
the proposal's children.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from afford.actions import LearningRoom, learning
from afford.actions.room import OBJECT, empty_room, subject_kind
from afford.affordances.careful import HeldOffset, held_offset
from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import AgentPose, Pose
from afford.seeding import Stream, rng

__all__ = ["OBJECT", "Collection", "collect", "collection_part", "empty_room", "generator_for", "probe_budget",
           "probe_heights", "room_world"]


def generator_for(seed: int, object_type: str, action: str, purpose: str) -> np.random.Generator:
    return rng(Stream.COLLECTION, seed, object_type, action, purpose)


_ROOM_CLIENTS: dict = {}  # pid -> this process's PhysicsClient for learning rooms


def room_world(catalogue: Catalogue, object_type: str, world: WorldConfig, *, rng: np.random.Generator):
    """A World of `object_type`'s empty learning room, built on this process's reused pybullet
    connection when no other open World holds it (else on a new one). Why: learning one drop
    model builds 14 rooms one after another (collection, 4 height bands, 6 bandwidth and 3
    mean-shift candidates), and a fresh connection costs its connect, disconnect and shape
    loading each time; a World on a reused connection is the same world bit for bit
    (afford.sim.world.PhysicsClient, tested), so the models are the same bytes. Keyed by process:
    a forked worker must not share its parent's connection."""
    import os

    from afford.sim import World
    from afford.sim.world import PhysicsClient

    client = _ROOM_CLIENTS.get(os.getpid())
    if client is None:
        client = _ROOM_CLIENTS[os.getpid()] = PhysicsClient()
    spec = empty_room(catalogue, object_type, world)
    return World(spec, catalogue, world, rng=rng, client=None if client.in_use else client)


@dataclass(frozen=True, eq=False)
class Collection:
    """Every attempt of one (type, action): params (n, d) in the action's frame (NaN where the
    attempt defined none, e.g. a refused drop) and whether it succeeded."""

    object_type: str
    action: str
    params: np.ndarray
    success: np.ndarray
    proposal: Mapping[str, object] = field(default_factory=dict)
    held_offset: HeldOffset | None = None
    """Drop: where the object sits in the hand, perceived once in the collection's room
    (:func:`perceived_held_offset`); None for other actions."""

    @property
    def attempts(self) -> int:
        return int(self.success.size)

    def successes(self, first: int | None = None) -> np.ndarray:
        """The parameters of the successes among the first `first` attempts (default: all)."""
        n = self.attempts if first is None else min(int(first), self.attempts)
        return self.params[:n][self.success[:n]]

    def prefix(self, first: int) -> Collection:
        return Collection(self.object_type, self.action, self.params[:first], self.success[:first],
                          self.proposal, self.held_offset)


HEIGHT_PROBE_ATTEMPTS = 50
"""Drop attempts per band of the height probe (HEIGHT_BANDS bands: at most 200 trials a type). 25 a band
left the tall box's better band 2 landings ahead of its lowest (within noise); at 50 it is 6
ahead, and at 100 13 (the probe's scores, seed 0; no held-out result was looked at to choose)."""
HEIGHT_MARGIN = 0.08
"""A band above the lowest is chosen only if its score beats every lower band's by more than this
(4 of 50 landings): a difference of a landing or two is noise, and ties go to the lowest band
(careful's release, and the first passes' collection)."""


PROBE_STOPS = ("sequential", "exhaustive")
DEFAULT_PROBE_STOP = "sequential"
"""How the height probe spends its drops. "sequential" (default since learn60): a band above the
lowest is not dropped at all, or stops being dropped, once it cannot win: its hits can be at
most its landings so far plus its attempts left, and it replaces the band chosen below it only
with more than HEIGHT_MARGIN more hits, so a band whose bound is not above that is done. The
chosen band, hence the collection and the model's data and choices, are exactly those of
"exhaustive" (every band's HEIGHT_PROBE_ATTEMPTS drops, the sixth pass's); only the probe's
record (its trials, and no hits for a band it stopped) and the budget differ. In the default
world it spares 150 drops of each type whose lowest band scores 46 of 50 or more (7 of 18)."""


def collection_part(action: str, drop_heights: str, *, catalogue: Catalogue | None = None,
                    object_type: str | None = None, seed: int = 0, world: WorldConfig | None = None,
                    rule=None, probe_stop: str | None = None):
    """The learning part a collection of `action` runs: drop's with its hand heights spanning
    `drop_heights` (afford.actions.drop.HEIGHT_SPANS; "chosen": the band :func:`probe_heights`
    chooses for `object_type`, which costs its trials, spent as `probe_stop` says, None:
    DEFAULT_PROBE_STOP); None (the action's own) for the others."""
    if action != "drop":
        return None
    from afford.actions.drop import DropLearning, DropRule

    rule = rule if rule is not None else DropRule.ON_TARGET
    if drop_heights != "chosen":
        return DropLearning(rule, heights=drop_heights)
    if catalogue is None or object_type is None:
        raise ValueError('drop heights "chosen" need the catalogue and the object type (a probe)')
    return probe_heights(catalogue, object_type, seed=seed, world=world, rule=rule,
                         stop=probe_stop or DEFAULT_PROBE_STOP)


def probe_budget(data: Collection) -> dict[str, int]:
    """The budget entry of the height probe that chose `data`'s heights ({"heights": trials}),
    read from its proposal's record; {} when no probe ran."""
    probe = data.proposal.get("height_probe")
    return {"heights": int(probe["trials"])} if probe else {}


def landing_offsets(params: np.ndarray) -> np.ndarray:
    """(n, 2): where each drop came to rest relative to the hand point, in the agent's frame
    (the held object's: the hold is canonical), from drop parameters (dx, dy, dyaw, dz) in the
    rest pose's frame. A sampler can aim away any constant offset; what it cannot remove is the
    offsets' scatter, so their concentration is what a band of heights is scored by."""
    from afford.actions.drop import hand_features

    h = hand_features(params)
    c, s = np.cos(h[:, 2]), np.sin(h[:, 2])
    return -np.stack((c * h[:, 0] + s * h[:, 1], -s * h[:, 0] + c * h[:, 1]), axis=1)


def concentration(offsets: np.ndarray, radius: float, steps: int = 20) -> int:
    """How many landing offsets lie within `radius` of the offsets' densest mean-shift mode (flat
    kernel of that radius, climbed from every offset): what a draw moved to that mode would hit
    (a band's refused or unsettled drops are not among them: misses). Deterministic; a count, so
    comparing bands needs no float tolerance."""
    if len(offsets) == 0:
        return 0
    centres = offsets.copy()
    for _ in range(steps):
        near = np.linalg.norm(centres[:, None, :] - offsets[None, :, :], axis=-1) <= radius
        centres = (near @ offsets) / near.sum(axis=1, keepdims=True)
    hits = (np.linalg.norm(centres[:, None, :] - offsets[None, :, :], axis=-1) <= radius).sum(axis=1)
    return int(hits.max())


def chosen_band(hits, margin: int) -> int:
    """The index of the band chosen by its hits, lowest first: a band replaces the one chosen
    below it only with more than `margin` more hits (so ties, and near ties, go low)."""
    best = 0
    for k in range(1, len(hits)):
        if hits[k] > hits[best] + margin:
            best = k
    return best


def probe_heights(catalogue: Catalogue, object_type: str, *, seed: int, world: WorldConfig | None = None,
                  rule=None, bands: int | None = None, attempts: int = HEIGHT_PROBE_ATTEMPTS,
                  stop: str = DEFAULT_PROBE_STOP):
    """The drop learning part restricted to the band of hand heights whose landings were most
    concentrated (:func:`concentration`, LANDING_TOLERANCE) in a probe of `attempts` drops per
    band (the "object" span, then the higher afford.actions.drop.height_bands), each band on a
    stream of its own ("heights-<k>"); ties, within HEIGHT_MARGIN, go to the lower band; `stop`
    (PROBE_STOPS) says whether a band that can no longer win is dropped to the end. Why: in the
    default world every type's collection released at 0.75 m, which topples the tall box (0.65 on
    target, 0.91-0.96 from 0.85-0.95 m), while spreading the collection over all heights cost the
    types that land best from low (docs/learning.md, fifth pass). Its trials are recorded in the
    proposal's "height_probe" with every band's attempts, landings and score (None for a band
    stopped before its end), and counted in the model's budget."""
    from afford.actions.drop import (
        HEIGHT_BANDS,
        DropLearning,
        DropRule,
        drop_height_range,
        height_bands,
    )
    from afford.geometry.landing import LANDING_TOLERANCE

    if stop not in PROBE_STOPS:
        raise ValueError(f"unknown probe stop {stop!r} (choose from: {', '.join(PROBE_STOPS)})")
    world = world or WorldConfig()
    rule = rule if rule is not None else DropRule.ON_TARGET
    # The first candidate is the "object" collection's own span (0.75 m in the default world):
    # when it wins, the collection is exactly that one (same part, same stream), so the model
    # draws as the "object" model does; the others are the higher bands of the "lowest" span.
    first = drop_height_range(subject_kind(catalogue, object_type).size[2], world, "object")
    spans = [first, *height_bands(world, bands or HEIGHT_BANDS)[1:]]
    margin = round(HEIGHT_MARGIN * attempts)
    hits, landed, made, best = [], [], [], 0
    for k, band in enumerate(spans):
        need = hits[best] + margin + 1 if k else 0  # the hits band k needs to replace the best
        give_up = None
        if stop == "sequential" and k:
            if need > attempts:  # it cannot win even if every drop hits: not dropped
                hits.append(None)
                landed.append(0)
                made.append(0)
                continue

            def give_up(ok: int, tried: int, need=need) -> bool:
                return ok + (attempts - tried) < need

        data = collect(catalogue, object_type, "drop", attempts, seed=seed, world=world,
                       part=DropLearning(rule, heights="chosen", band=band), purpose=f"heights-{k}",
                       give_up=give_up)
        made.append(data.attempts)
        landed.append(int(data.success.sum()))
        if data.attempts < attempts:  # stopped: it cannot win
            hits.append(None)
            continue
        hits.append(concentration(landing_offsets(data.params[data.success]), LANDING_TOLERANCE))
        if k and hits[k] > hits[best] + margin:
            best = k
    probe = (("bands", tuple(spans)), ("attempts", attempts), ("trials", sum(made)),
             ("made", tuple(made)), ("landed", tuple(landed)), ("hits", tuple(hits)),
             ("scores", tuple(None if h is None else h / attempts for h in hits)), ("chosen", spans[best]),
             ("stop", stop),
             ("score", f"share of a band's attempts within {LANDING_TOLERANCE:g} m of its landings' "
                       f"mean-shift mode (agent frame); a higher band must beat the one chosen below it by > {margin} hits"))
    if best == 0:
        return DropLearning(rule, heights="object", probe=probe)
    return DropLearning(rule, heights="chosen", band=spans[best], probe=probe)


def perceived_held_offset(room: LearningRoom) -> HeldOffset:
    """Where the room's object sits in the hand, read from perception exactly as careful reads it
    (afford.affordances.careful.held_offset): held at the default height by an agent near the
    room's centre, then perceived. It is put back on the floor afterwards; no physics step runs."""
    home = Pose.from_xyz_yaw(0.0, 0.0, room.half_z)
    room.w.set_object_pose(room.name, home)
    room.w.set_agent(AgentPose(-1.0, 0.0, 0.0))
    room.w.hold(room.name, room.world.default_hand_height)
    obs = room.w.perceive()
    off = held_offset(obs.object(room.name), obs, room.world, room.world.default_hand_height)
    room.w.set_object_pose(room.name, home)
    return off


def collect(
    catalogue: Catalogue,
    object_type: str,
    action: str,
    attempts: int,
    *,
    seed: int,
    world: WorldConfig | None = None,
    on_attempt: Callable[[], None] | None = None,
    enough: int | None = None,
    part=None,
    purpose: str = "collect",
    give_up: Callable[[int, int], bool] | None = None,
) -> Collection:
    """Try `action` on `object_type` up to `attempts` times in an empty room, stopping early once
    `enough` attempts succeeded (None: never). Attempts are sequential draws, so a collection that
    stopped after n attempts is exactly the first n of a full one. `part` replaces the action's
    learning part (e.g. drop's under another success rule, for a measurement); `purpose` names
    the stream (a probe's attempts are not the collection's). `give_up(successes, attempts made)`,
    asked after each attempt, stops it early too (a probe band that can no longer win)."""
    world = world or WorldConfig()
    part = part if part is not None else learning(action)
    if attempts <= 0:
        raise ValueError(f"attempts must be positive, got {attempts}")
    if enough is not None and enough <= 0:
        raise ValueError(f"enough must be positive, got {enough}")
    kind = subject_kind(catalogue, object_type)
    world_rng, proposal_rng = generator_for(seed, object_type, action, purpose).spawn(2)
    params = np.full((attempts, part.space.dimension), np.nan)
    success = np.zeros(attempts, dtype=bool)
    with room_world(catalogue, object_type, world, rng=world_rng) as w:
        room = LearningRoom(w, kind, world, OBJECT)
        proposal = part.proposal(room)
        offset = perceived_held_offset(room) if action == "drop" else None
        for i in range(attempts):
            row, success[i] = part.attempt(room, rng=proposal_rng)
            if row is not None:
                params[i] = row
            if on_attempt is not None:
                on_attempt()
            ok = int(success[: i + 1].sum())
            if (enough is not None and ok >= enough) or (give_up is not None and give_up(ok, i + 1)):
                params, success = params[: i + 1], success[: i + 1]
                break
    return Collection(object_type, action, params, success, dict(proposal), offset)
