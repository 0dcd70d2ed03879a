# Task 1: move an object to another place. Plan: move, pick, move, drop.
task: 1
name: move an object into a goal region on the floor
distractors: 0
targets: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick]
distractor_types: [cube, can, brick, rubberblock, icebox, tallbox, plank]
furniture: [sofa, table, armchair, shelf]
furniture_count: 2
region_size: [0.5, 0.5]
max_planning_time: 60
