# The cabinet tasks (beyond the paper) with the three methods' open/close positions: Task 4 (take
# the target out of a glass cabinet, close it, drop the target in a region) and Task 5 (search 2-4
# closed cabinets), 0 and 20 extra objects, 10 runs a cell. The learned method needs open/close
# models for the cabinet types (`afford learn --objects cabinet,glasscabinet`) beside the objects'.
#   afford evaluate --config cabinets --models MODELS --out runs/cabinets
name: cabinets
tasks: [4, 5]
distractors: [0, 20]
methods: [hand, careful, learned]
runs: 10
seed: 0
max_planning_time: 60.0
episode_timeout: 180.0
workers: 2
