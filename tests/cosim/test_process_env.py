"""What every process the CLI starts inherits: one BLAS thread unless the user sets another count
(cosim/__init__: a second OpenBLAS thread spins between the learner's small products and takes a
core's share from the trial workers)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

PROBE = ("import cosim, numpy, os, json, threadpoolctl; "
         "blas = [p['num_threads'] for p in threadpoolctl.threadpool_info() if p['user_api'] == 'blas']; "
         "print(json.dumps([os.environ['OPENBLAS_NUM_THREADS'], blas]))")


def probe(**env) -> list:
    base = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    r = subprocess.run([sys.executable, "-c", PROBE], env={**base, **env}, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_one_blas_thread_by_default_and_the_users_count_respected():
    assert probe() == ["1", [1]]
    assert probe(OPENBLAS_NUM_THREADS="2")[0] == "2"  # the user's count is kept (OpenBLAS may cap it)
