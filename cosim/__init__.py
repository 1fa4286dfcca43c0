"""Orchestration: scenarios, the co-simulation master, the zenoh bus, the CLI.

Kept import-light: `import cosim` pulls in neither zenoh nor DART.

One BLAS thread per process unless the user sets OPENBLAS_NUM_THREADS: the learner's linear
algebra is small (a store of 100 SARs), and numpy's OpenBLAS keeps a second thread that spins
between calls; on a 2-core machine it took 22 % of a core from the trial workers (the
experiment's process: 22 % in that thread against 7 % in the learner itself). Set here, before
the CLI imports numpy, and inherited by the learner and workers it starts.
"""

import os as _os

_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
