# Task 3: the goal is a pose in mid-air. Build a support under it, then drop the target on top.
# Plan: move, pick (support), move, drop, move, pick (target), move, drop.
task: 3
name: drop a support under a mid-air goal pose, then drop the target onto it
distractors: 0
targets: [cube, plank, slab, can, rubberblock, icebox, brick]
distractor_types: [cube, can, brick, rubberblock, icebox, tallbox, plank]
furniture: [sofa, table, armchair, shelf]
furniture_count: 2
supports: [crate]
tolerance_xy: 0.05
tolerance_z: 0.03
max_planning_time: 60
