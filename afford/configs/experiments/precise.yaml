# The paper's cells with 100 runs each: Wilson intervals of about +-9 points instead of +-30.
#   afford evaluate --config afford/configs/experiments/precise.yaml
name: precise
tasks: [1, 2, 3]
distractors: [0, 20]
methods: [hand, careful, learned]
runs: 100
seed: 0
max_planning_time: 300.0  # s, a safety limit only: the work budget decides (see paper.yaml)
episode_timeout: 420.0
workers: 2
