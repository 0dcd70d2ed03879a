name: paper
tasks:
- 1
- 2
- 3
distractors:
- 0
- 20
methods:
- hand
- learned
runs: 10
seed: 0
max_planning_time: 60.0
episode_timeout: 180.0
workers: 2
