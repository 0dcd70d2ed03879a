# Task 4 (beyond the paper, from its action set): the target is inside a cabinet with a hinged
# glass door (its contents are seen, but reached only with the door open). Open the door, pick the
# target from inside, close the door, drop the target in a goal region on the floor.
# Plan: move, open, move, pick-inside, move, close, move, drop (or drop before close): 8 steps.
task: 4
name: take the target out of a cabinet, close it, and put the target in a goal region
distractors: 0
targets: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick]
distractor_types: [cube, can, brick, rubberblock, icebox, tallbox, plank]
furniture: [sofa, table, armchair, shelf]
furniture_count: 2
cabinets: [glasscabinet]
cabinet_count: [1, 1]
region_size: [0.5, 0.5]
max_planning_time: 60
