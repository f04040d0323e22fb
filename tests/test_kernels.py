"""Every numeric kernel compiles (or loads from the cache) and runs on its example arguments."""
import importlib

import pytest

import mission.jit as jit

# the modules that declare kernels: importing them registers their kernels
for _name in ("gcs.station", "gcs.avoidance", "vehicle_sim.vehicle", "tools.runtime.lockstep"):
    importlib.import_module(_name)


def test_warm_up_compiles_every_kernel_from_its_examples():
    report = jit.warm_up(quiet=True)
    assert report["kernels"] == len(jit._REGISTRY) > 0
    for disp, examples in jit._REGISTRY:
        disp(*examples())  # each example set is valid input for its kernel
        if jit.jit_enabled():
            assert disp.signatures, disp.py_func.__qualname__


@pytest.mark.skipif(not jit.jit_enabled(), reason="NUMBA_DISABLE_JIT=1")
def test_a_float_division_by_zero_follows_numpy():
    @jit.kernel()
    def ratio(a, b):
        return a / b
    assert ratio(1.0, 0.0) == float("inf")
