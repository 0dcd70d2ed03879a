# The paper's setting (Table 1): every task, with 0 and 20 extra objects, the three methods
# (hand: the paper's baseline; careful: the held pose re-read after pickup; learned: the KDEs),
# 100 runs per cell (`--runs 10` gives the paper's own size). Run r of a cell uses the same scene seed and target type for every method
# (paired); target types are balanced over a cell's runs.
#   afford evaluate --task all            # -> runs/paper/
# Tasks 4 (cabinet) and 5 (search closed cabinets) are beyond the paper: extra columns, marked so.
name: paper
tasks: [1, 2, 3, 4, 5]
distractors: [0, 20]
methods: [hand, careful, learned]
runs: 100
seed: 0
# The planning budget is planner work (40 Fast Downward searches, 4000 stream calls: the defaults of
# afford.experiments.budget), the same for every method. The wall-clock limit is only a safety net, set
# high enough that it never decides an episode on a loaded 2-core machine (at 60 s it decided 5 of
# the 300 episodes of the first reference table, which made that table depend on the machine's load).
max_planning_time: 300.0  # s, safety limit only (its failures are recorded as "timeout")
episode_timeout: 420.0    # s, hard limit per episode (the worker is killed beyond it)
workers: 2
