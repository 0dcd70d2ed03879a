# Task 5 (beyond the paper: its future work, partial observability): the target is inside one of
# 2-4 closed opaque cabinets, and the agent does not know which: what is inside a closed cabinet
# is not perceived. Open a cabinet, look (perceive and replan), until the target is seen; then
# pick it up. Judged by success and by the number of cabinets opened.
task: 5
name: find the target in one of several closed cabinets and pick it up
distractors: 0
targets: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick]
distractor_types: [cube, can, brick, rubberblock, icebox, tallbox, plank]
furniture: [sofa, table, armchair, shelf]
furniture_count: 1
cabinets: [cabinet]
cabinet_count: [2, 4]
max_planning_time: 60
