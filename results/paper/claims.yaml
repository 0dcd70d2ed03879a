# The comparisons the README states about results/paper (checked by tests/results): in each cell,
# `better`'s success rate is above `worse`'s; `significant: true` also needs exact McNemar p < 0.05.
# At 10 runs a cell no comparison is significant, so none is claimed to be.
claims:
  - {task: 3, distractors: 0, better: careful, worse: hand, significant: false}
  - {task: 3, distractors: 20, better: careful, worse: hand, significant: false}
  - {task: 3, distractors: 0, better: careful, worse: learned, significant: false}
  - {task: 3, distractors: 20, better: careful, worse: learned, significant: false}
  - {task: 4, distractors: 20, better: learned, worse: hand, significant: false}
