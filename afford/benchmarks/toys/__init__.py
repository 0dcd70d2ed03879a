"""Toy planning problems with no physics: the 1-D blocker world (`one_d`) and a planar afford-like
scene (`afford_toy`). The planner benchmark times them as irrelevant objects grow, and the planner's
tests use them; they ship with the package so `python -m afford.benchmarks.planner` runs from an
installed copy, not only from a checkout."""
