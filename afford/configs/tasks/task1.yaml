# Task 1: move an object to another place. Plan: move, pick, move, drop.
# Targets: every pickupable type that fits the 0.5 m goal region (all but the crate, which is a
# support), boxes and meshes alike; target types are balanced over a sweep's runs
# (afford/tasks/balance.py). Distractors: the same types.
# Success (afford/tasks/place.py): the footprint rule, the target's whole floor footprint in the
# region; the centre rule (its box centre above the region) is recorded beside it.
task: 1
name: move an object into a goal region on the floor
distractors: 0
targets: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick,
          duck, teddy, soccerball, mug, jenga, lego, domino, bunny, random_000]
distractor_types: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick,
                   duck, teddy, soccerball, mug, jenga, lego, domino, bunny, random_000]
furniture: [sofa, table, armchair, shelf]
furniture_count: 2
region_size: [0.5, 0.5]
max_planning_time: 60
