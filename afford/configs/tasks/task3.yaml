# Task 3: the goal is a pose in mid-air. Build a support under it, then drop the target on top.
# Plan: move, pick (support), move, drop, move, pick (target), move, drop.
# Targets: the types that can rest on a support (flat-bottomed: the boxes, the can, the lego
# brick and the flat random_000); the meshes that topple, roll or never land upright (duck, teddy,
# ball, mug, jenga, domino, bunny) are left out, since no drop could rest them at a pose. The
# support is the large flat-topped crate. Distractors: every type.
task: 3
name: drop a support under a mid-air goal pose, then drop the target onto it
distractors: 0
targets: [cube, plank, slab, can, rubberblock, icebox, brick, lego, random_000]
distractor_types: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick,
                   duck, teddy, soccerball, mug, jenga, lego, domino, bunny, random_000]
furniture: [sofa, table, armchair, shelf]
furniture_count: 2
supports: [crate]
tolerance_xy: 0.05
tolerance_z: 0.03
max_planning_time: 60
