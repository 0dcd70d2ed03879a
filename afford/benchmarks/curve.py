"""The learning curve of `afford learn --curve --generic`, with its types in `--jobs` processes.

`python -m afford.benchmarks.curve --types cube,teddy --sizes 25,50,150,400 --trials 300 --jobs 2
--out DIR` learns the models of the `--generic-types` (by default every catalogue object) as `afford
learn` does, to collect what the generic line is fitted on (not with --no-generic), fits the CLI's
leave-one-type-out generic models over them (each curve type's generic model is trained on all the
others, as `afford learn --curve --generic` does over all types), and writes DIR/learning_curve.csv
and .png: the same points as the CLI's curve (afford.affordances.curve.learning_curve), which runs
its types one after another.
"""

from __future__ import annotations

import argparse
import logging
import tempfile
from pathlib import Path


def main(argv=None) -> int:
    from afford.affordances.curve import learning_curve, plot_curve, write_curve_csv
    from afford.affordances.learning import DEFAULT_ATTEMPTS, learn_models
    from afford.cli.learn import _leave_one_out_generic
    from afford.config import load_catalogue

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--types", required=True, help="comma-separated object types")
    ap.add_argument("--sizes", default="25,50,100,200,400,800")
    ap.add_argument("--trials", type=int, default=300, help="held-out trials per point")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--generic-types", default=None,
                    help="comma-separated types the generic line is trained on (default: every catalogue "
                         "object; each curve type is left out of its own generic model)")
    ap.add_argument("--no-generic", action="store_true",
                    help="no generic line (spares learning every type first)")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)
    cat, types = load_catalogue(), a.types.split(",")
    unknown = [t for t in types if t not in cat.objects]
    if unknown:
        ap.error(f"unknown object types: {', '.join(unknown)} (the catalogue has: {', '.join(cat.objects)})")
    generic = None
    if not a.no_generic:
        trained = list(cat.objects) if a.generic_types is None else a.generic_types.split(",")
        trained += [t for t in types if t not in trained]
        collections: dict = {}
        with tempfile.TemporaryDirectory() as tmp:
            learn_models(cat, Path(tmp), types=trained, seed=a.seed, jobs=a.jobs,
                         collections=collections)
        every = _leave_one_out_generic(cat, trained, collections, DEFAULT_ATTEMPTS, a.seed)
        generic = {key: model for key, model in every.items() if key[0] in types}
    points = learning_curve(cat, types, sizes=tuple(int(s) for s in a.sizes.split(",")),
                            seed=a.seed, eval_trials=a.trials, generic=generic, jobs=a.jobs)
    a.out.mkdir(parents=True, exist_ok=True)
    print(write_curve_csv(points, a.out / "learning_curve.csv"))
    print(plot_curve(points, a.out / "learning_curve.png"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
