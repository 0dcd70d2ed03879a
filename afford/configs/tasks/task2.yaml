# Task 2: the agent is boxed in by furniture; a movable blocker fills the only gap.
# Plan: move, pick (blocker), move, drop (inside), move, pick (target).
task: 2
name: move the blocker out of the gap, then pick up the target outside
distractors: 0
targets: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick]
distractor_types: [cube, can, brick, rubberblock, icebox, tallbox, plank]
blockers: [crate]
max_planning_time: 60
