"""afford: task-and-motion planning with learned affordances."""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
# One BLAS thread per process, unless the user says otherwise (this takes effect only if afford is
# imported before numpy loads BLAS, as the CLI does). afford's matrices are small (a KDE's few
# hundred points) and its parallelism is processes, one per core (`--jobs`): a multi-threaded BLAS
# in each of them oversubscribed the cores. Measured on 2 cores, `afford learn` with the default
# budget: 119 s wall / 223 s CPU with OpenBLAS's default threads, 71 s / 126 s with one (the
# models byte-identical).

__version__ = "0.1.0"
