name: paper
tasks:
- 1
- 2
- 3
- 4
- 5
distractors:
- 0
- 20
methods:
- hand
- careful
- learned
runs: 100
seed: 0
max_planning_time: 300.0
max_search_calls: 40
max_stream_calls: 4000
replan: 0
episode_timeout: 420.0
workers: 2
world: {}
