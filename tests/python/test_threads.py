"""`import elastoslide` keeps idle OpenMP and OpenBLAS threads from spinning into each
other's work (README, Benchmarks: Threads) and leaves a user's own settings alone."""

import os
import subprocess
import sys

PRINT_SETTINGS = (
    "import os, elastoslide; "
    "print(os.environ['OMP_WAIT_POLICY'], os.environ['OPENBLAS_THREAD_TIMEOUT'])"
)


def settings_after_import(**preset):
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "OPENBLAS_THREAD_TIMEOUT")}
    env.update(preset)
    done = subprocess.run([sys.executable, "-c", PRINT_SETTINGS], capture_output=True, text=True, env=env,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout.split()


def test_import_sets_the_thread_settings():
    assert settings_after_import() == ["passive", "20"]


def test_user_settings_are_kept():
    assert settings_after_import(OMP_WAIT_POLICY="active", OPENBLAS_THREAD_TIMEOUT="28") == ["active", "28"]
