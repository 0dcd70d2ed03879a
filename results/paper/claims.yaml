# The comparisons the README states about results/paper (checked by tests/results): in each cell,
# `better`'s success rate is above `worse`'s; `significant: true` also needs exact McNemar p < 0.05.
# At 100 runs a cell these are every paired gap with p < 0.05 in the committed table.
claims:
  # careful beats the paper's hand design: every cell
  - {task: 1, distractors: 0, better: careful, worse: hand, significant: true}
  - {task: 1, distractors: 20, better: careful, worse: hand, significant: true}
  - {task: 2, distractors: 0, better: careful, worse: hand, significant: true}
  - {task: 2, distractors: 20, better: careful, worse: hand, significant: true}
  - {task: 3, distractors: 0, better: careful, worse: hand, significant: true}
  - {task: 3, distractors: 20, better: careful, worse: hand, significant: true}
  - {task: 4, distractors: 0, better: careful, worse: hand, significant: true}
  - {task: 4, distractors: 20, better: careful, worse: hand, significant: true}
  - {task: 5, distractors: 0, better: careful, worse: hand, significant: true}
  - {task: 5, distractors: 20, better: careful, worse: hand, significant: true}
  # learned beats careful: Task 1 with no extra objects
  - {task: 1, distractors: 0, better: learned, worse: careful, significant: true}
  # careful beats learned: Task 3, Task 5
  - {task: 3, distractors: 0, better: careful, worse: learned, significant: true}
  - {task: 3, distractors: 20, better: careful, worse: learned, significant: true}
  - {task: 5, distractors: 0, better: careful, worse: learned, significant: true}
  - {task: 5, distractors: 20, better: careful, worse: learned, significant: true}
  # learned beats the paper's hand design: Task 1 with no extra objects, Tasks 3 and 4
  - {task: 1, distractors: 0, better: learned, worse: hand, significant: true}
  - {task: 3, distractors: 0, better: learned, worse: hand, significant: true}
  - {task: 3, distractors: 20, better: learned, worse: hand, significant: true}
  - {task: 4, distractors: 0, better: learned, worse: hand, significant: true}
  - {task: 4, distractors: 20, better: learned, worse: hand, significant: true}
