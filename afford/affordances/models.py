"""Affordance models, one KDE per (object type, action): the public names of the four modules
they are split into, for callers that want them in one place.

- :mod:`afford.affordances.spaces`: the parameters each action's model is learned over;
- :mod:`afford.affordances.model`: the model and how it is fitted;
- :mod:`afford.affordances.files`: models as files, staleness;
- :mod:`afford.affordances.learning`: collect, fit and save; the default models directory.
"""

from afford.affordances.files import (
    FORMAT,
    load_models,
    model_keys,
    model_paths,
    read_model,
    save_model,
    stale_reasons,
)
from afford.affordances.learning import (
    CRITERIA,
    DEFAULT_ATTEMPTS,
    DEFAULT_CRITERION,
    DEFAULT_ENOUGH,
    DEFAULT_SELECT_TRIALS,
    MODELS_ENV,
    SUCCESS_MULTIPLIERS,
    default_models_dir,
    ensure_models,
    learn_model,
    learn_models,
    missing_models,
)
from afford.affordances.model import (
    AffordanceModel,
    ModelError,
    ModelStatus,
    fit_model,
    type_digest,
    world_digest,
)
from afford.affordances.spaces import ACTIONS, SPACES, ActionSpace

__all__ = [
    "ACTIONS", "CRITERIA", "DEFAULT_ATTEMPTS", "DEFAULT_CRITERION", "DEFAULT_ENOUGH", "DEFAULT_SELECT_TRIALS", "FORMAT",
    "MODELS_ENV", "SPACES", "SUCCESS_MULTIPLIERS", "ActionSpace", "AffordanceModel", "ModelError",
    "ModelStatus", "default_models_dir", "ensure_models", "fit_model", "learn_model", "learn_models",
    "load_models", "missing_models", "model_keys", "model_paths", "read_model", "save_model",
    "stale_reasons", "type_digest", "world_digest",
]
