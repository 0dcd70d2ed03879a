# A tiny sweep for CI: every task, no distractors, both samplers, one run each (6 episodes).
#   afford evaluate --config afford/configs/experiments/smoke.yaml --out runs/smoke
name: smoke
tasks: [1, 2, 3]
distractors: [0]
methods: [hand, learned]
runs: 1
seed: 0
max_planning_time: 10.0
episode_timeout: 60.0
workers: 2
