# The paper's setting (Table 1): every task, with 0 and 20 extra objects, the three methods
# (hand: the paper's baseline; careful: the held pose re-read after pickup; learned: the KDEs),
# 10 runs per cell. Run r of a cell uses the same scene seed and target type for every method
# (paired); target types are balanced over a cell's runs.
#   afford evaluate --task all            # -> runs/paper/
# Tasks 4 (cabinet) and 5 (search closed cabinets) are beyond the paper: extra columns, marked so.
name: paper
tasks: [1, 2, 3, 4, 5]
distractors: [0, 20]
methods: [hand, careful, learned]
runs: 10
seed: 0
max_planning_time: 60.0   # s, the planner's budget per episode (the same for both methods)
episode_timeout: 180.0    # s, hard limit per episode (the worker is killed beyond it)
workers: 2
