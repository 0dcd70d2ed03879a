# How the answer depends on the world, on Task 1 (whose outcome is one drop) with no extra
# objects, the three methods, 6 runs per value (target types balanced, paired across methods and
# values). Run it with a swept world parameter:
#   afford evaluate --config sensitivity --sweep release_noise=0,0.05,0.1,0.2 --out runs/noise
#   afford evaluate --config sensitivity --sweep min_hand_height=0.3,0.5,0.75 --out runs/hand
# (a min_hand_height below 0.75 m is a crouching agent: not AI2-Thor's, but it shows what the
# hand's limit costs each method)
name: sensitivity
tasks: [1]
distractors: [0]
methods: [hand, careful, learned]
runs: 6
seed: 0
max_planning_time: 30.0
episode_timeout: 120.0
workers: 2
