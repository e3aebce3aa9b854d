"""Shared helpers for the fmpy tests: they load target/fmu/<unit>.fmu exactly as an outside
tool would (fmpy's FMU2Slave on the unzipped archive), set and get by variable name, and
capture the FMU's log through fmpy's formatting logger proxy."""

import ctypes
import os
import pathlib
import shutil
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

ROOT = pathlib.Path(__file__).resolve().parents[1]
# ADCS_FMU_DIR: run the tests against other packaged FMUs (e.g. a build of an earlier commit)
FMU_DIR = pathlib.Path(os.environ.get("ADCS_FMU_DIR", ROOT / "target" / "fmu"))
UNITS = ("adcs_plant", "adcs_sensors", "adcs_gnc")


def fmu_path(unit):
    p = FMU_DIR / f"{unit}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: run scripts/build-fmus first")
    return str(p)


_extracted = {}


def unzipped(unit):
    """One extraction per unit and test session (like an importer's cache)."""
    if unit not in _extracted:
        _extracted[unit] = extract(fmu_path(unit))
    return _extracted[unit]


class Unit:
    """An FMU2Slave with name-based access and a captured log."""

    def __init__(self, unit, instance_name=None, logging_on=False, unzip_dir=None):
        self.unit = unit
        self.md = read_model_description(fmu_path(unit))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.var = {v.name: v for v in self.md.modelVariables}
        self.messages = []  # (status, category, message)
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzip_dir or unzipped(unit),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name or unit,
        )
        self._callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(_free)
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(ctypes.byref(self._callbacks))
        self.slave.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self.time = 0.0

    def _log(self, env, name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def log_text(self):
        return "\n".join(m for _, _, m in self.messages)

    # --- values by name
    def names(self, base):
        """Scalar names of an array variable, in declaration order (row-major)."""
        return [n for n in self.vr if n == base or n.startswith(base + "[")]

    def _typed(self, names):
        t = self.var[names[0]].type
        return t, [self.vr[n] for n in names]

    def set(self, name, value):
        names = self.names(name)
        vals = np.atleast_1d(np.asarray(value, dtype=float)).ravel().tolist()
        assert len(vals) == len(names), f"{name}: {len(vals)} values for {len(names)} scalars"
        t, vrs = self._typed(names)
        if t == "Real":
            self.slave.setReal(vrs, vals)
        elif t == "Integer":
            self.slave.setInteger(vrs, [int(v) for v in vals])
        else:
            self.slave.setBoolean(vrs, [bool(v) for v in vals])

    def get(self, name):
        names = self.names(name)
        t, vrs = self._typed(names)
        if t == "Real":
            vals = self.slave.getReal(vrs)
        elif t == "Integer":
            vals = self.slave.getInteger(vrs)
        else:
            vals = self.slave.getBoolean(vrs)
        arr = np.array(vals, dtype=float)
        if len(names) == 1 and names[0] == name:
            return arr[0]
        if len(names) == 9 and names[0].endswith("[1,1]"):
            return arr.reshape(3, 3)
        if len(names) == 12 and names[0].endswith("[1,1]"):
            return arr.reshape(4, 3)
        return arr

    # --- life cycle
    def init(self, start=0.0, stop=None, **params):
        self.slave.setupExperiment(startTime=start, stopTime=stop)
        for k, v in params.items():
            self.set(k, v)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()
        self.time = start
        return self

    def step(self, h):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        try:
            self.slave.terminate()
        except Exception:
            pass
        self.slave.freeInstance()
        # fmpy's formatting proxy forwards every FMU's messages to the logger installed last;
        # point it back at a logger that outlives this Unit, or a later message would call
        # into a freed callback.
        repoint_log_proxy()


_libc = ctypes.CDLL(None)
_libc.calloc.restype = ctypes.c_void_p
_libc.calloc.argtypes = [ctypes.c_size_t, ctypes.c_size_t]
_libc.free.argtypes = [ctypes.c_void_p]


def _calloc(n, size):
    return _libc.calloc(n, size)


def _free(p):
    _libc.free(p)


_PERSISTENT_LOGGER = None


def repoint_log_proxy():
    """fmpy's native formatting proxy keeps ONE Python logger for every FMU in the process;
    point it at a logger that lives as long as the process (after a Unit is gone)."""
    global _PERSISTENT_LOGGER
    from fmpy.fmi1 import printLogMessage
    from fmpy.logging import addLoggerProxy

    if _PERSISTENT_LOGGER is None:
        _PERSISTENT_LOGGER = fmi2CallbackLoggerTYPE(printLogMessage)
    cb = fmi2CallbackFunctions()
    cb.logger = _PERSISTENT_LOGGER
    addLoggerProxy(ctypes.byref(cb))


@pytest.fixture(scope="session", autouse=True)
def _temporary_files_inside_pytest_basetemp(tmp_path_factory):
    """fmpy unzips every FMU it opens with tempfile.mkdtemp() and leaves the directory behind
    (dozens per run, about 1 MB each); point Python's temporary directory at pytest's own base
    directory for the session, which pytest prunes (the last three runs are kept)."""
    d = tmp_path_factory.mktemp("tempfile")
    old = tempfile.tempdir
    tempfile.tempdir = str(d)
    yield
    tempfile.tempdir = old


@pytest.fixture(autouse=True)
def _log_proxy_outlives_each_test():
    """After every test, point fmpy's process-wide formatting proxy back at a logger that lives
    as long as the process: a test that frees its instance without `Unit.free` (or builds its own
    callbacks) would otherwise leave it calling a callback that is garbage once the test's objects
    are collected, and a later FMU's message would crash the interpreter (seen once: a warning at
    fmi2ExitInitializationMode in test_thousand_instantiate_free_cycles_do_not_grow_memory)."""
    yield
    repoint_log_proxy()


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


@pytest.fixture
def tmpdir_path():
    d = tempfile.mkdtemp()
    yield pathlib.Path(d)
    shutil.rmtree(d, ignore_errors=True)


def principal_angle(a1, a2):
    """Principal rotation angle of A1 A2^T [rad], robust near 0 (atan2 of the skew part)."""
    a = a1 @ a2.T
    s = 0.5 * np.linalg.norm([a[1, 2] - a[2, 1], a[2, 0] - a[0, 2], a[0, 1] - a[1, 0]])
    c = 0.5 * (np.trace(a) - 1.0)
    return np.arctan2(s, c)
