# A tiny sweep for CI: every task, no distractors, the three methods, one run each (9 episodes).
#   afford evaluate --config afford/configs/experiments/smoke.yaml --out runs/smoke
name: smoke
tasks: [1, 2, 3]
distractors: [0]
methods: [hand, careful, learned]
runs: 1
seed: 0
max_planning_time: 10.0
episode_timeout: 60.0
workers: 2
