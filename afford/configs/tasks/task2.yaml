# Task 2: the agent is boxed in by furniture; a movable blocker fills the only gap.
# Plan: move, pick (blocker), move, drop (inside), move, pick (target).
# Blockers come from the whole catalogue, off-centre gripped, rolling, bouncing and toppling ones
# included; any of them, centred in the 0.6 m gap, leaves less than the agent's 0.4 m. Inside, the
# floor is tight (afford/tasks/unblock.py), so where the blocker lands decides whether the way out
# is free. Success: only when the target is held.
task: 2
name: move the blocker out of the gap, then pick up the target outside
distractors: 0
targets: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick,
          duck, teddy, soccerball, mug, jenga, lego, domino, bunny, random_000]
distractor_types: [cube, plank, slab, tallbox, can, rubberblock, icebox, brick,
                   duck, teddy, soccerball, mug, jenga, lego, domino, bunny, random_000]
blockers: [crate, cube, plank, slab, tallbox, can, rubberblock, icebox, brick,
           duck, teddy, soccerball, mug, jenga, lego, domino, bunny, random_000]
max_planning_time: 60
