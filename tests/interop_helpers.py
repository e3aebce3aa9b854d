"""Helpers of the interoperability tests (issue 6): the same FMUs driven by independent FMI
importers -- fmpy (FMU2Slave by hand, simulate_fmu), libcosim (PyPI libcosimpy) and fmi-sim
(the Rust FMI simulator, installed by scripts/install-fmi-sim into .tools/) -- and the whole
loop of master/systems/adcs_default.ssd in libcosim and in an fmpy loop driven by the SSD.

Bit-identity across tools. The plant and the GNC use the step size they are given, so two
importers give bit-identical outputs only when they call fmi2DoStep with the same (t, h) and set
the same input values. Each importer has its own time arithmetic, written out in `grid_*`:

- fmpy simulate_fmu:  t_k = t0 + k h,        h_k = t_{k+1} - t_k   (fmpy.simulation.simulateCS)
- fmi-sim 0.7.0:      t_k = t0 + k h,        h_k = h               (fmi-sim src/sim/fmi2/cs.rs)
- libcosim 0.11.2:    t_k = (k h_ns) / 1e9,  h_k = t_{k+1} - t_k   (integer ns, cosim/time.hpp)
- our master `adcs`:  t_k = (k h_ns) / 1e9,  h_k = h_ns / 1e9      (master/src/scheduler.rs)

so the reference a tool is compared with is FMU2Slave driven by hand on that tool's grid.

Input values. A tool samples an input file at t_k: by interpolation for Reals, the row in force
for Integers and Booleans -- and tools differ at a node: fmpy takes the row at t_k (the value
after an event), fmi-sim 0.7.0 the row before it (src/sim/interpolation.rs `find_index` with
after_event = false in its CS loop). Our input files are therefore written so that every
reading agrees (`Signals.table`): the values of step k are on two rows, at t_k - DELTA and t_k
(DELTA = 1e-12 s), so that an input is constant over [t_k - DELTA, t_k] and changes between
t_k and t_{k+1} - DELTA (linearly for Reals, as a step for Integers and Booleans). Left and
right limits at t_k are then equal, and linear interpolation at a node is exact in binary64
whatever formula a tool uses (0 * v + 1 * v, or v + 1 * (v - v)). DELTA is far below fmpy's
isclose (relative 1e-9), so fmpy does not take the rows at t_k - DELTA for extra
communication points."""

import csv
import ctypes
import os
import pathlib
import shutil
import subprocess
import tempfile
import time as _time

import numpy as np
from fmpy import read_model_description

from conftest import ROOT, UNITS, Unit, fmu_path  # noqa: F401 (UNITS: re-exported)

H = 0.1  # default communication step of every unit [s] (ICD "The loop")
H_NS = 100_000_000
ORBIT_S = 5677.0  # one orbit of the default scenario (T = 5676.8 s), as the CI loop runs it
FMI_SIM = ROOT / ".tools" / "bin" / "fmi-sim"
CROSSCHECK = ROOT / "tests" / "crosscheck"
SSD = ROOT / "master" / "systems" / "adcs_default.ssd"
MASTER = ROOT / "target" / "release" / "adcs"


# ----------------------------------------------------------------------------- model descriptions

_md = {}


def md(unit):
    if unit not in _md:
        _md[unit] = read_model_description(fmu_path(unit))
    return _md[unit]


def variables(unit):
    return {v.name: v for v in md(unit).modelVariables}


def names_of(unit, causality):
    return [v.name for v in md(unit).modelVariables if v.causality == causality]


def expand(unit, base):
    """Scalar names of a (possibly array) variable, declaration order (row-major)."""
    return [n for n in variables(unit) if n == base or n.startswith(base + "[")]


def expand_params(unit, params):
    """{'omega0_BN_B': [..], 'seed': 7} -> {'omega0_BN_B[1]': .., 'seed': 7} (scalar names)."""
    out = {}
    for k, v in params.items():
        names = expand(unit, k)
        vals = np.atleast_1d(np.asarray(v, dtype=float)).ravel()
        assert len(names) == len(vals), (unit, k)
        for n, x in zip(names, vals):
            t = variables(unit)[n].type
            out[n] = bool(x) if t == "Boolean" else int(x) if t == "Integer" else float(x)
    return out


# ----------------------------------------------------------------------------- fmpy's log proxy

# fmpy formats an FMU's variadic log message in a native proxy (fmpy/logging/linux64/logging.so,
# addLoggerProxy) that keeps ONE Python logger in a static variable (s_logger), for every FMU
# in the process: conftest.Unit points it at each new Unit's own logger, so after that Unit is
# garbage-collected any FMU message through the proxy -- fmpy's defaultCallbacks too, which
# simulate_fmu and FMU2Slave.instantiate() use -- calls a freed ctypes callback (a crash, or a
# "TypeError ... not callable" printed). These helpers point it back at a logger that lives as
# long as the process whenever a Unit of theirs is gone.
from conftest import repoint_log_proxy as repoint_fmpy_log_proxy  # noqa: E402


# ----------------------------------------------------------------------------- time grids


def grid_fmpy(n, h=H, t0=0.0):
    t = [t0 + k * h for k in range(n + 1)]
    return [(t[k], t[k + 1] - t[k]) for k in range(n)]


def grid_fmi_sim(n, h=H, t0=0.0):
    return [(t0 + k * h, h) for k in range(n)]


def grid_ns(n, h_ns=H_NS):
    t = [(k * h_ns) / 1e9 for k in range(n + 1)]
    return [(t[k], t[k + 1] - t[k]) for k in range(n)]


def grid_master(n, h_ns=H_NS):
    return [((k * h_ns) / 1e9, h_ns / 1e9) for k in range(n)]


# ----------------------------------------------------------------------------- signals and CSV


DELTA = 1e-12  # lead of each input row before its communication point (module docstring)


class Signals:
    """Input (or output) values at the communication points: row k at t_k, columns by scalar
    name (floats; Integers and Booleans as 0/1 floats)."""

    def __init__(self, unit, time, names, values):
        self.unit = unit
        self.time = np.asarray(time, dtype=float)
        self.names = list(names)
        self.values = np.asarray(values, dtype=float)
        assert self.values.shape == (len(self.time), len(self.names))

    def types(self):
        v = variables(self.unit)
        return [v[n].type for n in self.names]

    def row(self, k):
        return self.values[k]

    def table(self):
        """The input file's rows (module docstring): (t_0, v_0), then for k >= 1
        (t_k - DELTA, v_k), (t_k, v_k)."""
        t = [self.time[0]]
        v = [self.values[0]]
        for k in range(1, len(self.time)):
            t += [self.time[k] - DELTA, self.time[k]]
            v += [self.values[k], self.values[k]]
        return np.array(t), np.array(v)

    def structured(self):
        """fmpy's input format: a structured array ('time', then one field per input) of the
        input file's rows."""
        t, v = self.table()
        dt = [("time", np.float64)]
        for n, ty in zip(self.names, self.types()):
            dt.append((n, {"Real": np.float64, "Integer": np.int32, "Boolean": np.bool_}[ty]))
        a = np.zeros(len(t), dtype=dt)
        a["time"] = t
        for j, n in enumerate(self.names):
            a[n] = v[:, j]
        return a

    def write(self, path):
        t, v = self.table()
        write_csv(path, t, self.names, v, self.types())

    @classmethod
    def read(cls, unit, path, h=H):
        """The communication-point rows (t == k h exactly) of an input file."""
        names, t, v = read_csv(path)
        n = int(round(t[-1] / h))
        grid = np.array([k * h for k in range(n + 1)])
        rows = [int(np.flatnonzero(t == tk)[-1]) for tk in grid]
        return cls(unit, grid, names, v[rows])


def fmt(x, typ="Real"):
    if typ in ("Integer", "Boolean"):
        return str(int(x))
    return repr(float(x))


def write_csv(path, time, names, values, types):
    """A CSV by the FMI Cross-Check rules (Appendix B): comma separated, quoted names in the
    first line, 'time' first, C float literals (shortest round-trip repr), booleans 0/1."""
    with open(path, "w", newline="") as f:
        f.write(",".join(f'"{n}"' for n in ["time"] + list(names)) + "\n")
        for k in range(len(time)):
            f.write(",".join([fmt(time[k])] + [fmt(values[k][j], types[j]) for j in range(len(names))]) + "\n")


def read_csv(path):
    """(names without 'time', time array, values array) of a cross-check CSV (or fmi-sim's)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip() for h in rows[0]]
    data = [[_num(x) for x in r] for r in rows[1:] if r]
    a = np.array(data, dtype=float)
    assert header[0] == "time", header
    return header[1:], a[:, 0], a[:, 1:]


def _num(x):
    x = x.strip()
    if x in ("true", "True"):
        return 1.0
    if x in ("false", "False"):
        return 0.0
    return float(x)


def read_opt(path):
    opt = {}
    for line in pathlib.Path(path).read_text().splitlines():
        line = line.split("//")[0].strip()
        if line:
            k, v = [s.strip() for s in line.split(",", 1)]
            opt[k] = float(v)
    return opt


# ----------------------------------------------------------------------------- unit cases

# Each unit alone: its start values (parameters differing from the defaults, so that a tool
# that drops start values shows), its number of 0.1 s steps, and the outputs
# kept in the cross-check reference (<= 10 "important variables", the rules' recommendation).
CASES = {
    "adcs_plant": dict(
        params={"omega0_BN_B": [0.03, -0.02, 0.05], "h_rw0": 0.4, "orbit_nu0": 0.5, "orbit_e": 0.01},
        n=300,
        outputs=["A_BN[1,1]", "A_BN[2,3]", "A_BN[3,1]", "omega_BN_B[1]", "omega_BN_B[2]", "omega_BN_B[3]",
                 "h_rw", "b_B[1]", "m_applied[1]", "rw_torque_applied"],
    ),
    "adcs_sensors": dict(
        params={"seed": 7, "st_misalignment": [1e-4, -2e-4, 5e-5]},
        n=300,
        outputs=["mag_b[1]", "mag_b[2]", "mag_valid", "mag_seq", "st_n", "st_s[1,1]", "st_id[1]", "st_seq",
                 "st_status", "st_q[4]"],  # at most 10 (the cross-check rules)
    ),
    "adcs_gnc": dict(
        params={"bdot_tau": 1.0, "handover_dwell": 20.0},
        n=300,
        outputs=["m_cmd[1]", "m_cmd[2]", "m_cmd[3]", "rw_torque_cmd", "mode", "A_BN_est[1,1]", "A_BN_est[2,3]",
                 "omega_BN_B_est[1]", "omega_BN_B_est[3]", "qm_valid"],
    ),
}


def rot(axis, angle):
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def make_inputs(unit):
    """The input signals of a unit's case, on the grid t_k = k h (k = 0..n)."""
    n = CASES[unit]["n"]
    t = np.array([k * H for k in range(n + 1)])
    names = names_of(unit, "input")
    if unit == "adcs_plant":
        # m_cmd: sines of 40 A m^2 (beyond the +-30 A m^2 saturation), the wheel torque 35 mN m
        # (beyond the 26.5 mN m clamp): every branch of the actuator model is exercised.
        v = np.column_stack([
            40.0 * np.sin(2 * np.pi * t / 7.0),
            40.0 * np.sin(2 * np.pi * t / 11.0 + 1.0),
            40.0 * np.cos(2 * np.pi * t / 13.0),
            0.035 * np.sin(2 * np.pi * t / 17.0 + 0.3),
        ])
        assert names == ["m_cmd[1]", "m_cmd[2]", "m_cmd[3]", "rw_torque_cmd"], names
        return Signals(unit, t, names, v)
    if unit == "adcs_sensors":
        # a body turning at 0.01 rad/s (0.57 deg/s: the real head tracks, with smear) about a
        # fixed axis k, from a start attitude: A(t) = exp(w t [k x]) A0, so omega_BN_B = -w k;
        # the field a 30 uT vector turning slowly in N; a circular orbit of 6878 km at 40 deg;
        # the Sun and the Moon fixed directions.
        a0 = rot([0.3, -0.5, 0.8], 1.1)
        k_axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
        w_rad_s, a_m, inc = 0.01, 6878e3, np.radians(40.0)
        n_orb = np.sqrt(3.986004418e14 / a_m**3)
        sun = np.array([0.2, -0.9, -0.39]) / np.linalg.norm([0.2, -0.9, -0.39])
        moon = np.array([-0.6, 0.3, 0.74]) / np.linalg.norm([-0.6, 0.3, 0.74])
        rows = []
        for tk in t:
            a = rot(k_axis, w_rad_s * tk) @ a0
            b_n = 3e-5 * np.array([np.cos(1e-3 * tk), 0.3 * np.sin(1e-3 * tk), -0.8])
            u = n_orb * tk
            r = a_m * np.array([np.cos(u), np.sin(u) * np.cos(inc), np.sin(u) * np.sin(inc)])
            v = a_m * n_orb * np.array([-np.sin(u), np.cos(u) * np.cos(inc), np.cos(u) * np.sin(inc)])
            rows.append(np.concatenate([a.ravel(), a @ b_n, r, v, -w_rad_s * k_axis, sun, moon]))
        assert names == [f"A_BN[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)] + [
            f"{b}[{i}]" for b in ("b_B", "r_N", "v_N", "omega_BN_B", "sun_N", "moon_N") for i in (1, 2, 3)], names
        return Signals(unit, t, names, np.array(rows))
    if unit == "adcs_gnc":
        return gnc_inputs_from_plant_and_sensors(t, names)
    raise KeyError(unit)


def gnc_inputs_from_plant_and_sensors(t, names):
    """The GNC's inputs are measurements: the default plant (tumbling at 0.08 rad/s per axis,
    no command) seen by the default sensors, Gauss-Seidel plant -> sensors with fmpy, one row
    per communication point."""
    n = len(t) - 1
    plant = Unit("adcs_plant", "gnc_inputs_plant").init()
    sens = Unit("adcs_sensors", "gnc_inputs_sensors")
    try:
        sens.slave.setupExperiment(startTime=0.0)
        sens.slave.enterInitializationMode()
        sens.set("A_BN", plant.get("A_BN"))
        sens.set("b_B", plant.get("b_B"))
        sens.slave.exitInitializationMode()
        rows = []

        def row():
            r = []
            for name in names:
                src = plant if name in ("h_rw",) or name.startswith("r_N") else sens
                r.append(float(src.get(name)))
            return r

        rows.append(row())
        for k in range(n):
            plant.step(H)
            sens.set("A_BN", plant.get("A_BN"))
            sens.set("b_B", plant.get("b_B"))
            sens.step(H)
            rows.append(row())
    finally:
        plant.free()
        sens.free()
        repoint_fmpy_log_proxy()
    v = np.array(rows)
    return Signals("adcs_gnc", t, names, v)


def crosscheck_dir(unit):
    return CROSSCHECK / unit


def committed_inputs(unit):
    """The committed input signals tests/crosscheck/<unit>/<unit>_in.csv (communication points)."""
    return Signals.read(unit, crosscheck_dir(unit) / f"{unit}_in.csv")


# ----------------------------------------------------------------------------- cross-check files

# Tolerance of each reference (the RelTol of <unit>_ref.opt): a result passes when, for every
# Real variable of <unit>_ref.csv, max_k |y_k - y_ref,k| <= RelTol * max_k |y_ref,k| (the
# signal's own scale; RelTol alone for a signal that is 0 throughout), and every Integer and
# Boolean variable is equal at every row. What the numbers rest on (tests/INTEROP.md): on this
# platform every importer reproduces the references bit for bit; the plant's and the sensors'
# outputs change by < 1e-12 of their scale when an importer's time arithmetic changes the last
# bit of t or h; the GNC's MEKF amplifies such a last-bit change of h to ~3e-6 of a signal's
# scale over the 30 s of the reference (a gain of ~1e9 on a last-bit change), hence 1e-4.
RELTOL = {"adcs_plant": 1e-9, "adcs_sensors": 1e-9, "adcs_gnc": 1e-4}
XC_STOP = 30.0  # s: 300 steps of 0.1 s, 301 rows


def write_opt(path, stop=XC_STOP, step=H, reltol=1e-9):
    pathlib.Path(path).write_text(
        f"StartTime, 0.0\nStopTime, {stop!r}\nStepSize, {step!r}\nRelTol, {reltol!r}\n")


def make_crosscheck(unit, out_dir=None):
    """Writes tests/crosscheck/<unit>/: <unit>_in.csv (the unit's inputs, layout of the module
    docstring), <unit>_ref.csv (fmpy simulate_fmu with the FMU's default parameters, the
    CASES[unit]["outputs"] subset, one row per communication point), <unit>_ref.opt, ReadMe.txt."""
    d = pathlib.Path(out_dir or crosscheck_dir(unit))
    d.mkdir(parents=True, exist_ok=True)
    sig = make_inputs(unit)
    sig.write(d / f"{unit}_in.csv")
    # the reference from the file just written, as a cross-checker would read it
    sig = Signals.read(unit, d / f"{unit}_in.csv")
    n = len(sig.time) - 1
    outs = CASES[unit]["outputs"]
    t, v = run_fmpy_simulate(unit, {}, sig, n, outputs=outs)
    types = [variables(unit)[o].type for o in outs]
    write_csv(d / f"{unit}_ref.csv", t, outs, v, types)
    write_opt(d / f"{unit}_ref.opt", stop=round(n * H, 9), reltol=RELTOL[unit])
    import fmpy

    (d / "ReadMe.txt").write_text(README_TEMPLATE.format(
        unit=unit, n=n, stop=round(n * H, 9), h=H, reltol=RELTOL[unit], fmpy=fmpy.__version__, delta=DELTA,
        inputs=INPUT_NOTES[unit], outputs=", ".join(outs), guid=md(unit).guid))
    return d


INPUT_NOTES = {
    "adcs_plant": "m_cmd[1..3] = 40 A m^2 sines (periods 7, 11, 13 s; beyond the +-30 A m^2 "
                  "saturation) and rw_torque_cmd = 35 mN m sine (period 17 s; beyond the 26.5 mN m clamp)",
    "adcs_sensors": "A_BN(t): a body turning at 0.01 rad/s about a fixed axis from a fixed start "
                    "attitude, omega_BN_B its rate; b_B(t) = A_BN(t) b_N(t) with a 30 uT field turning slowly "
                    "in N; r_N, v_N a circular orbit of 6878 km at 40 deg; sun_N, moon_N fixed directions; "
                    "the real star tracker (st_ideal = false, the default)",
    "adcs_gnc": "the measurements of the default plant (tip-off tumbling at 0.08 rad/s per axis, "
                "no command) by the default sensors (seed 1), run plant -> sensors with fmpy: "
                "mag_*, st_* from the sensors, h_rw and r_N from the plant",
}

README_TEMPLATE = """FMI Cross-Check reference results of {unit}.fmu (FMI 2.0, Co-Simulation, linux64)
====================================================================================

Files (layout of the FMI Cross-Check rules 4.1, section 9.1.4 and Appendix B):
  {unit}_in.csv    input signals of every input variable of the FMU
  {unit}_ref.csv   reference results, {outputs}
  {unit}_ref.opt   StartTime, StopTime, StepSize (the communication step), RelTol

How they were made: scripts/make-crosscheck (tests/interop_helpers.py, make_crosscheck) with
fmpy {fmpy}: fmpy.simulate_fmu(target/fmu/{unit}.fmu, start_time=0, stop_time={stop},
output_interval={h}, input=<{unit}_in.csv>, output=<the variables above>), i.e. fixed
communication steps of {h} s ({n} steps, {stop} s), every parameter at the FMU's default (no
start values), inputs set at each communication point before fmi2DoStep, results after
initialisation and after every step. FMU guid {guid}.

Inputs: {inputs}. The values of communication point t_k stand on two rows, at t_k - {delta} s
and at t_k, so that left and right limits at t_k are equal: an importer reads the same values
whether it takes the row before or after a node, and linear interpolation at a node is exact.

Tolerance: a result passes when every Real variable satisfies
    max_k |y(t_k) - y_ref(t_k)| <= RelTol * max_k |y_ref(t_k)|   (RelTol = {reltol})
and every Integer and Boolean variable is equal at every row. tests/test_crosscheck.py has fmpy
(FMU2Slave and simulate_fmu), libcosim (PyPI libcosimpy 0.0.6) and fmi-sim 0.7.0 reproduce this
file on linux64: fmpy bit for bit; libcosim (t_k = k * 100000000 ns / 1e9) and fmi-sim (h = 0.1
exactly), whose time arithmetic changes the last bit of t or h, within the tolerance (observed:
plant < 1e-13 and sensors 0 of a signal's scale, GNC < 3e-6: its MEKF amplifies a last-bit
change of the step size, see tests/INTEROP.md).
"""


def load_crosscheck(unit):
    d = crosscheck_dir(unit)
    opt = read_opt(d / f"{unit}_ref.opt")
    sig = Signals.read(unit, d / f"{unit}_in.csv", h=opt["StepSize"])
    names, t, v = read_csv(d / f"{unit}_ref.csv")
    return opt, sig, names, t, v


def tolerance_failures(unit, names, got, ref, reltol):
    """The variables outside the tolerance of the cross-check ReadMe: [(name, error, allowed)]."""
    bad = []
    typ = variables(unit)
    for j, name in enumerate(names):
        err = float(np.max(np.abs(got[:, j] - ref[:, j])))
        if typ[name].type == "Real":
            scale = float(np.max(np.abs(ref[:, j])))
            allowed = reltol * (scale if scale > 0 else 1.0)
        else:
            allowed = 0.0
        if not err <= allowed:
            bad.append((name, err, allowed))
    return bad


# ----------------------------------------------------------------------------- FMU2Slave by hand


def read_all(u, names):
    """Values of scalar variables (any type) as floats, in `names` order."""
    out = np.empty(len(names))
    groups = {}
    for j, n in enumerate(names):
        groups.setdefault(u.var[n].type, []).append(j)
    for typ, idx in groups.items():
        vrs = [u.vr[names[j]] for j in idx]
        if typ == "Real":
            vals = u.slave.getReal(vrs)
        elif typ == "Integer":
            vals = u.slave.getInteger(vrs)
        else:
            vals = u.slave.getBoolean(vrs)
        out[idx] = np.array(vals, dtype=float)
    return out


def write_all(u, names, values):
    groups = {}
    for j, n in enumerate(names):
        groups.setdefault(u.var[n].type, []).append(j)
    for typ, idx in groups.items():
        vrs = [u.vr[names[j]] for j in idx]
        vals = [values[j] for j in idx]
        if typ == "Real":
            u.slave.setReal(vrs, [float(x) for x in vals])
        elif typ == "Integer":
            u.slave.setInteger(vrs, [int(x) for x in vals])
        else:
            u.slave.setBoolean(vrs, [bool(x) for x in vals])


def run_by_hand(unit, params, signals, grid, outputs=None, instance_name="by_hand"):
    """fmpy's FMU2Slave driven by hand: parameters and row 0 of the inputs in initialisation
    mode, then for each (t_k, h_k) of `grid`: inputs of row k, fmi2DoStep(t_k, h_k). Returns
    the outputs (all, or `outputs`) after initialisation and after every step: (n+1, m)."""
    outputs = outputs or names_of(unit, "output")
    sp = expand_params(unit, params)
    u = Unit(unit, instance_name)
    try:
        s = u.slave
        s.setupExperiment(startTime=grid[0][0])
        s.enterInitializationMode()
        write_all(u, list(sp), list(sp.values()))
        if signals is not None:
            write_all(u, signals.names, signals.row(0))
        s.exitInitializationMode()
        rows = [read_all(u, outputs)]
        for k, (t, h) in enumerate(grid):
            if signals is not None and 0 < k < len(signals.time):  # a short table: last row held
                write_all(u, signals.names, signals.row(k))
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            rows.append(read_all(u, outputs))
        return np.array(rows)
    finally:
        u.free()
        repoint_fmpy_log_proxy()


# ----------------------------------------------------------------------------- fmpy simulate_fmu


def run_fmpy_simulate(unit, params, signals, n, h=H, outputs=None):
    """fmpy.simulate_fmu with start values and an input signal (structured array); the
    communication step is the output interval. Returns (time, values (n+1, m))."""
    from fmpy import simulate_fmu

    outputs = outputs or names_of(unit, "output")
    repoint_fmpy_log_proxy()
    res = simulate_fmu(
        fmu_path(unit),
        start_time=0.0,
        stop_time=round(n * h, 9),
        output_interval=h,
        start_values=expand_params(unit, params),
        input=None if signals is None else signals.structured(),
        output=outputs,
    )
    return res["time"], np.column_stack([res[name].astype(float) for name in outputs])


# ----------------------------------------------------------------------------- fmi-sim


def fmi_sim_available():
    return FMI_SIM.exists()


def run_fmi_sim(unit, params, input_csv, n, h=H, workdir=None):
    """`.tools/bin/fmi-sim --model U.fmu -i in.csv -o out.csv co-simulation -s 0 -f T
    --output-interval h --init-values name=value ...`. Returns (names, time, values)."""
    wd = pathlib.Path(workdir or tempfile.mkdtemp(prefix="fmisim_"))
    out = wd / f"{unit}_out.csv"
    cmd = [str(FMI_SIM), "--model", fmu_path(unit)]
    if input_csv is not None:
        cmd += ["-i", str(input_csv)]
    cmd += ["-o", str(out), "co-simulation", "-s", "0", "-f", repr(round(n * h, 9)), "--output-interval", repr(h)]
    for k, v in expand_params(unit, params).items():
        cmd += ["--init-values", f"{k}={str(v).lower() if isinstance(v, bool) else v}"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if r.returncode != 0:
        raise RuntimeError(f"fmi-sim failed ({r.returncode}):\n{' '.join(cmd)}\n{r.stdout}\n{r.stderr}")
    names, t, v = read_csv(out)
    if workdir is None:
        shutil.rmtree(wd, ignore_errors=True)
    return names, t, v


# ----------------------------------------------------------------------------- libcosim


def _cosim():
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    from libcosimpy import CosimExecution, CosimManipulator, CosimObserver, CosimSlave
    from libcosimpy.CosimEnums import CosimVariableType

    return CosimExecution.CosimExecution, CosimSlave.CosimLocalSlave, CosimObserver.CosimObserver, \
        CosimManipulator.CosimManipulator, CosimVariableType


def ts_samples(observer, slave, vr, kind, from_step, count):
    """Time-series samples through libcosimc directly: libcosimpy 0.0.6's
    time_series_*_samples trims its result by counting step numbers equal to 0, so it drops a
    sample whenever step 0 is among them. Returns (steps, times_ns, values)."""
    from libcosimpy._internal import libcosimc
    from libcosimpy.CosimObserver import CosimObserver

    ct = ctypes.c_double if kind == "Real" else ctypes.c_int
    fn = libcosimc()["cosim_observer_slave_get_real_samples" if kind == "Real" else
                     "cosim_observer_slave_get_integer_samples"]
    fn.restype = ctypes.c_int64
    fn.argtypes = [ctypes.POINTER(CosimObserver), ctypes.c_int, ctypes.c_uint32, ctypes.c_int64, ctypes.c_size_t,
                   ctypes.POINTER(ct), ctypes.POINTER(ctypes.c_int64), ctypes.POINTER(ctypes.c_int64)]
    vals = (ct * count)()
    steps = (ctypes.c_int64 * count)()
    times = (ctypes.c_int64 * count)()
    got = fn(observer.ptr(), slave, vr, from_step, count, vals, steps, times)
    if got < 0:
        raise RuntimeError("cosim_observer_slave_get_*_samples failed")
    return np.array(steps[:got]), np.array(times[:got]), np.array(vals[:got], dtype=float)


class CosimUnits:
    """Several FMUs as local slaves of one libcosim execution (fixed step, integer ns), not
    connected: each is given its parameters and row 0 of its inputs as initial values, then
    before each step the override manipulator sets row k. Reals and Integers are read from a
    time-series observer (every step, step 0 included), Booleans from a last-value observer
    after each step (libcosim has no Boolean time series: row 0 of a Boolean is not seen)."""

    def __init__(self, step_ns=H_NS):
        Execution, self.LocalSlave, Observer, Manipulator, self.VT = _cosim()
        self.ex = Execution.from_step_size(step_ns)
        self.ts = Observer.create_time_series()
        self.last = Observer.create_last_value()
        self.manip = Manipulator.create_override()
        assert self.ex.add_observer(self.ts) and self.ex.add_observer(self.last)
        assert self.ex.add_manipulator(self.manip)
        self.slaves = []
        self._keep = []

    def add(self, unit, instance_name, params, signals, fmu=None):
        slave = self.LocalSlave(fmu_path=str(fmu or fmu_path(unit)), instance_name=instance_name)
        self._keep.append(slave)
        idx = self.ex.add_local_slave(slave)
        assert idx >= 0, f"cosim_execution_add_slave failed for {instance_name}"
        vr = {v.name.decode(): v.reference for v in self.ex.slave_variables(idx)}
        v = variables(unit)
        init = dict(expand_params(unit, params))
        if signals is not None:
            init.update(dict(zip(signals.names, signals.row(0))))
        for name, val in init.items():
            t = v[name].type
            ok = (self.ex.real_initial_value(idx, vr[name], float(val)) if t == "Real" else
                  self.ex.integer_initial_value(idx, vr[name], int(val)) if t == "Integer" else
                  self.ex.boolean_initial_value(idx, vr[name], bool(val)))
            assert ok, (instance_name, name)
        outs = names_of(unit, "output")
        for name in outs:
            if v[name].type != "Boolean":
                kind = self.VT.REAL if v[name].type == "Real" else self.VT.INTEGER
                assert self.ts.start_time_series(idx, vr[name], kind)
        self.slaves.append(dict(unit=unit, name=instance_name, idx=idx, vr=vr, signals=signals, outputs=outs,
                                bools={n: [np.nan] for n in outs if v[n].type == "Boolean"}))
        return idx

    def _override(self, s, k):
        sig = s["signals"]
        if sig is None or k >= len(sig.time):  # a short table: the last row stays set
            return
        v = variables(s["unit"])
        by = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
        for name, val in zip(sig.names, sig.row(k)):
            by[v[name].type][0].append(s["vr"][name])
            by[v[name].type][1].append(val)
        if by["Real"][0]:
            assert self.manip.slave_real_values(s["idx"], by["Real"][0], [float(x) for x in by["Real"][1]])
        if by["Integer"][0]:
            assert self.manip.slave_integer_values(s["idx"], by["Integer"][0], [int(x) for x in by["Integer"][1]])
        if by["Boolean"][0]:
            assert self.manip.slave_boolean_values(s["idx"], by["Boolean"][0], [bool(x) for x in by["Boolean"][1]])

    def run(self, n):
        """n steps, one cosim_execution_step each (inputs of row k set before step k)."""
        for k in range(n):
            if k > 0:
                for s in self.slaves:
                    self._override(s, k)
            assert self.ex.step(), f"cosim_execution_step failed at step {k}"
            for s in self.slaves:
                if s["bools"]:
                    names = list(s["bools"])
                    vals = self.last.last_boolean_values(s["idx"], [s["vr"][m] for m in names])
                    for m, x in zip(names, vals):
                        s["bools"][m].append(float(x))
        return {s["name"]: self._collect(s, n) for s in self.slaves}

    def _collect(self, s, n):
        v = variables(s["unit"])
        cols = []
        for name in s["outputs"]:
            if v[name].type == "Boolean":
                cols.append(np.array(s["bools"][name]))
            else:
                steps, _, vals = ts_samples(self.ts, s["idx"], s["vr"][name], v[name].type, 0, n + 1)
                assert list(steps) == list(range(n + 1)), (name, steps[:5], len(steps))
                cols.append(vals)
        return np.column_stack(cols)


def thread_cpu_times():
    """{tid: CPU seconds (user + system)} of every thread of this process."""
    tick = os.sysconf("SC_CLK_TCK")
    out = {}
    for tid in os.listdir("/proc/self/task"):
        try:
            with open(f"/proc/self/task/{tid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            out[int(tid)] = (int(fields[11]) + int(fields[12])) / tick
        except OSError:
            pass
    return out


# ----------------------------------------------------------------------------- the SSD


class Ssd:
    """The parts of an SSD a co-simulation needs, read with fmpy's own SSP data model
    (fmpy.ssp.ssd.handle_system, after validating against fmpy's SSP 1.0 schema): fmpy's
    read_ssd only opens .ssp archives, so the .ssd file is parsed here and handed to it."""

    def __init__(self, path):
        from fmpy.ssp import ssd as fssd
        from lxml import etree

        self.path = pathlib.Path(path).resolve()
        root = etree.parse(str(self.path)).getroot()
        fssd.validate_tree(root, "SystemStructureDescription.xsd")
        system = fssd.handle_system(root.find("ssd:System", namespaces=fssd.ns), filename=str(self.path))
        self.components = {}
        for c in system.elements:
            params = {}
            for b in c.parameterBindings:
                for ps in b.parameterValues:
                    for p in ps.parameters:
                        params[p.name] = (p.type, p.value)
            self.components[c.name] = dict(
                source=(self.path.parent / c.source).resolve(),
                connectors=[(k.name, k.kind) for k in c.connectors],
                params=params,
            )
        self.connections = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
                            for c in system.connections]
        de = root.find("ssd:DefaultExperiment", namespaces=fssd.ns)
        self.start_time = float(de.get("startTime", 0.0)) if de is not None else 0.0
        self.stop_time = float(de.get("stopTime")) if de is not None and de.get("stopTime") else None

    def unit_of(self, comp):
        return pathlib.Path(self.components[comp]["source"]).stem


# ----------------------------------------------------------------------------- the loop, fmpy

LOOP_RECORD = {
    "plant": ["A_BN", "omega_BN_B", "h_rw"],
    "gnc": ["mode", "A_BN_est", "omega_BN_B_est"],
}


def _typed(value_type):
    from fmpy.fmi2 import fmi2Boolean, fmi2Integer, fmi2Real

    return {"Real": fmi2Real, "Integer": fmi2Integer, "Boolean": fmi2Boolean}[value_type]


class Link:
    """All connections of one type from one component to another, as ctypes arrays."""

    def __init__(self, src, dst, typ, src_vrs, dst_vrs):
        from fmpy.fmi2 import fmi2ValueReference

        self.src, self.dst, self.typ = src, dst, typ
        n = len(src_vrs)
        self.n = n
        self.svr = (fmi2ValueReference * n)(*src_vrs)
        self.dvr = (fmi2ValueReference * n)(*dst_vrs)
        self.buf = (_typed(typ) * n)()

    def get(self, slaves):
        s = slaves[self.src]
        getattr(s, f"fmi2Get{self.typ}")(s.component, self.svr, self.n, self.buf)

    def put(self, slaves):
        s = slaves[self.dst]
        getattr(s, f"fmi2Set{self.typ}")(s.component, self.dvr, self.n, self.buf)


def loop_fmpy(ssd, stop_time, scheme="gauss-seidel", order=("plant", "sensors", "gnc"), h_ns=H_NS,
              record_every=1, record=LOOP_RECORD, seed=None):
    """The SSD's system run with fmpy FMU2Slave instances, connections taken from the SSD.

    scheme "gauss-seidel": our master's algorithm (master/src/scheduler.rs): initialisation in
    `order`, each unit exiting initialisation mode and passing its outputs on before the next
    one exits; each step, in `order`, a unit's inputs are set from its sources' latest outputs
    and it steps; (t, h) = (k h_ns / 1e9, h_ns / 1e9).
    scheme "jacobi": libcosim's fixed-step algorithm: every unit steps from the outputs of the
    previous communication point (one step of delay on every connection); initialisation as
    libcosim does it (start values, setup, N = 3 rounds of set-inputs-get-outputs in
    initialisation mode, exit, one transfer); (t, h) = (k h_ns / 1e9, t_{k+1} - t_k).

    Returns (t, {"comp.var": array}) sampled every `record_every` steps (step 0 included)."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    repoint_fmpy_log_proxy()
    comps = list(ssd.components)
    units = {c: ssd.unit_of(c) for c in comps}
    slaves = {}
    dirs = []
    for c in comps:
        src = str(ssd.components[c]["source"])
        m = read_model_description(src)
        d = extract(src)
        dirs.append(d)
        s = FMU2Slave(guid=m.guid, unzipDirectory=d, modelIdentifier=m.coSimulation.modelIdentifier,
                      instanceName=c)
        s.instantiate()
        slaves[c] = s
    try:
        vrs = {c: {v.name: v for v in md(units[c]).modelVariables} for c in comps}
        # links grouped by (src, dst, type)
        groups = {}
        for a, ac, b, bc in ssd.connections:
            va, vb = vrs[a][ac], vrs[b][bc]
            assert va.type == vb.type, (a, ac, b, bc)
            assert va.causality == "output" and vb.causality == "input", (a, ac, b, bc)
            groups.setdefault((a, b, va.type), ([], []))
            groups[(a, b, va.type)][0].append(va.valueReference)
            groups[(a, b, va.type)][1].append(vb.valueReference)
        links = [Link(a, b, t, sv, dv) for (a, b, t), (sv, dv) in groups.items()]
        into = {c: [l for l in links if l.dst == c] for c in comps}
        out_of = {c: [l for l in links if l.src == c] for c in comps}

        def set_params(c):
            for name, (typ, value) in ssd.components[c]["params"].items():
                vr = [vrs[c][name].valueReference]
                if typ == "Real":
                    slaves[c].setReal(vr, [float(value)])
                elif typ == "Integer":
                    slaves[c].setInteger(vr, [int(value)])
                else:
                    slaves[c].setBoolean(vr, [value in ("true", "1")])
            if seed is not None and "seed" in vrs[c]:
                slaves[c].setInteger([vrs[c]["seed"].valueReference], [int(seed)])

        n = int(round((stop_time - ssd.start_time) * 1e9 / h_ns))
        t0 = ssd.start_time
        # recording
        rec_names = []
        rec_sets = []
        for c, bases in record.items():
            for b in bases:
                names = [x for x in vrs[c] if x == b or x.startswith(b + "[")]
                rec_names += [f"{c}.{x}" for x in names]
                rec_sets.append((c, vrs[c][names[0]].type, [vrs[c][x].valueReference for x in names]))
        n_rec = n // record_every + 1
        out = np.empty((n_rec, len(rec_names)))
        times = np.empty(n_rec)
        rec_bufs = [(c, typ, len(v), (ctypes.c_uint32 * len(v))(*v), (_typed(typ) * len(v))())
                    for c, typ, v in rec_sets]

        def sample(i, t):
            times[i] = t
            j = 0
            for c, typ, m, vr, buf in rec_bufs:
                getattr(slaves[c], f"fmi2Get{typ}")(slaves[c].component, vr, m, buf)
                out[i, j:j + m] = buf[:]
                j += m

        if scheme == "gauss-seidel":
            for c in order:
                slaves[c].setupExperiment(startTime=t0, stopTime=t0 + n * h_ns / 1e9)
                set_params(c)
                slaves[c].enterInitializationMode()
            for c in order:
                slaves[c].exitInitializationMode()
                for l in out_of[c]:
                    l.get(slaves)
                    l.put(slaves)
            sample(0, t0)
            h = h_ns / 1e9
            for k in range(n):
                t = t0 + (k * h_ns) / 1e9
                for c in order:
                    for l in into[c]:
                        l.get(slaves)
                        l.put(slaves)
                    slaves[c].doStep(currentCommunicationPoint=t, communicationStepSize=h)
                if (k + 1) % record_every == 0:
                    sample((k + 1) // record_every, t0 + ((k + 1) * h_ns) / 1e9)
        elif scheme == "jacobi":
            for c in comps:
                set_params(c)
            for c in comps:
                slaves[c].setupExperiment(startTime=t0, stopTime=t0 + n * h_ns / 1e9)
                slaves[c].enterInitializationMode()
            for _ in range(len(comps)):
                for l in links:
                    l.get(slaves)
                for l in links:
                    l.put(slaves)
            for c in comps:
                slaves[c].exitInitializationMode()
            for l in links:
                l.get(slaves)
            for l in links:
                l.put(slaves)
            sample(0, t0)
            for k in range(n):
                t = t0 + (k * h_ns) / 1e9
                t1 = t0 + ((k + 1) * h_ns) / 1e9
                for c in comps:
                    slaves[c].doStep(currentCommunicationPoint=t, communicationStepSize=t1 - t)
                for l in links:
                    l.get(slaves)
                for l in links:
                    l.put(slaves)
                if (k + 1) % record_every == 0:
                    sample((k + 1) // record_every, t1)
        else:
            raise ValueError(scheme)
        return times, {name: out[:, j] for j, name in enumerate(rec_names)}
    finally:
        for s in slaves.values():
            try:
                s.terminate()
            except Exception:
                pass
            s.freeInstance()  # fmpy's freeInstance also closes the library (once)
        for d in dirs:
            shutil.rmtree(d, ignore_errors=True)


# ----------------------------------------------------------------------------- the loop, libcosim


def loop_libcosim(ssd_path, stop_time, h_ns=H_NS, record=LOOP_RECORD, record_every=1):
    """CosimExecution.from_ssp_file(ssd, step) run to stop_time with simulate_until, the
    recorded variables from a time-series observer. Returns (t, {"comp.var": array})."""
    Execution, _, Observer, _, VT = _cosim()
    ex = Execution.from_ssp_file(str(ssd_path), step_size=h_ns)
    n = int(round(stop_time * 1e9 / h_ns))
    obs = Observer.create_time_series(buffer_size=n + 10)
    assert ex.add_observer(obs)
    idx = {i.name.decode(): i.index for i in ex.slave_infos()}
    plan = []
    for c, bases in record.items():
        vs = {v.name.decode(): v for v in ex.slave_variables(idx[c])}
        for b in bases:
            for name in [x for x in vs if x == b or x.startswith(b + "[")]:
                kind = "Integer" if vs[name].type == VT.INTEGER.value else "Real"
                assert obs.start_time_series(idx[c], vs[name].reference, VT.INTEGER if kind == "Integer" else VT.REAL)
                plan.append((f"{c}.{name}", idx[c], vs[name].reference, kind))
    assert ex.simulate_until(int(round(stop_time * 1e9))), "simulate_until failed"
    st = ex.status()
    assert st.current_time == int(round(stop_time * 1e9)), st
    out = {}
    t = None
    for name, i, vr, kind in plan:
        steps, times, vals = ts_samples(obs, i, vr, kind, 0, n + 1)
        assert len(steps) == n + 1 and steps[0] == 0 and steps[-1] == n, (name, len(steps))
        out[name] = vals[::record_every]
        t = times[::record_every] / 1e9
    return t, out


# ----------------------------------------------------------------------------- our master


def master_ready():
    return MASTER.exists()


def run_master(stop_time, out_dir, extra=()):
    """`target/release/adcs run --stop T --out DIR --no-plots -q` on the default system.
    Returns (wall seconds, metrics dict, (t, {column: array}) of results.csv)."""
    import json

    cmd = [str(MASTER), "run", "--stop", repr(float(stop_time)), "--out", str(out_dir), "--no-plots", "-q",
           *extra]
    t0 = _time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=str(ROOT), timeout=1800)
    wall = _time.monotonic() - t0
    if r.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)} answered {r.returncode}:\n{r.stdout}\n{r.stderr}")
    metrics = json.loads((pathlib.Path(out_dir) / "metrics.json").read_text())
    names, t, v = read_csv(pathlib.Path(out_dir) / "results.csv")
    return wall, metrics, (t, {n: v[:, j] for j, n in enumerate(names)})


# ----------------------------------------------------------------------------- mission figures


def mat_series(rec, prefix):
    return np.stack([rec[f"{prefix}[{i},{j}]"] for i in (1, 2, 3) for j in (1, 2, 3)], axis=1).reshape(-1, 3, 3)


def vec_series(rec, prefix):
    return np.stack([rec[f"{prefix}[{i}]"] for i in (1, 2, 3)], axis=1)


def angle_series(a1, a2):
    """Principal angle of A1 A2^T per sample [deg] (skew part and atan2, as the master)."""
    r = np.einsum("nij,nkj->nik", a1, a2)
    s = 0.5 * np.linalg.norm(np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]],
                                      axis=1), axis=1)
    c = 0.5 * (np.trace(r, axis1=1, axis2=2) - 1.0)
    return np.degrees(np.arctan2(s, c))


def figures(t, rec, window=None, settling_time_s=3000.0, detumble_rate=0.05):
    """The mission figures as ICD.md / master/src/metrics.rs define them, from samples:
    detumble_time_s (first true |w| <= 0.05 rad/s), handover_time_s (first gnc.mode == 2),
    APE (principal angle of plant.A_BN vs the identity target) and AD error (angle between
    gnc.A_BN_est and plant.A_BN), as 99.73th percentiles (numpy's linear, type 7, as the master)
    over `window` = (t_from, t_to), by default handover + settling to the end (None if empty)."""
    t = np.asarray(t)
    w = np.linalg.norm(vec_series(rec, "plant.omega_BN_B"), axis=1)
    a = mat_series(rec, "plant.A_BN")
    e = mat_series(rec, "gnc.A_BN_est")
    mode = np.asarray(rec["gnc.mode"])
    ape = angle_series(a, np.broadcast_to(np.eye(3), a.shape))
    ad = angle_series(e, a)
    k = np.flatnonzero(w <= detumble_rate)
    det = float(t[k[0]]) if len(k) else None
    k = np.flatnonzero(mode == 2)
    hand = float(t[k[0]]) if len(k) else None
    if window is None:
        window = (hand + settling_time_s, np.inf) if hand is not None else None
    f = dict(detumble_time_s=det, handover_time_s=hand, window=window, ape_p9973_deg=None, ad_error_p9973_deg=None)
    if window is not None:
        sel = (t >= window[0]) & (t <= window[1])
        if sel.any():
            f["ape_p9973_deg"] = float(np.percentile(ape[sel], 99.73))
            f["ad_error_p9973_deg"] = float(np.percentile(ad[sel], 99.73))
            f["window_samples"] = int(sel.sum())
    return f


def scenario_metrics():
    """[metrics] of the master's default scenario (master/systems/default.toml)."""
    import tomllib

    return tomllib.loads((ROOT / "master" / "systems" / "default.toml").read_text()).get("metrics", {})


def compare_figures(fig, ref, rec, t, h=H, delay_steps=0):
    """Rows (figure, value, reference value, allowed difference, pass) comparing the figures of
    a run with the master's (`ref`), the run's records `rec` at times `t` giving its rates.

    Tolerances (tests/INTEROP.md): detumbling and handover times within 2 % of the master's;
    APE 99.73 % within 0.1 deg + 5 %; AD error 99.73 %: a master whose coupling has
    `delay_steps` more steps of loop delay than ours sees the estimate lag the truth by
    delay_steps * h, so its AD error may exceed ours by up to deg(delay_steps h |w|) (99.73 %
    of |w| over the window) + 20 % + 0.005 deg, and is never below half of ours. With no delay
    (the same algorithm) every figure must agree to 1e-9 relative. A figure that one run has and
    the other has not (None: not reached, or an empty window) fails."""
    rows = []
    same = delay_steps == 0

    def row(name, allowed_fn):
        a, b = fig.get(name), ref.get(name)
        if a is None or b is None:
            rows.append((name, a, b, None, a is None and b is None))
            return
        allowed = 1e-9 * max(abs(b), 1e-300) if same else allowed_fn(a, b)
        lo = 0.5 * b if (name == "ad_error_p9973_deg" and not same) else -np.inf
        rows.append((name, a, b, allowed, bool(abs(a - b) <= allowed and a >= lo)))

    row("detumble_time_s", lambda a, b: 0.02 * b)
    row("handover_time_s", lambda a, b: 0.02 * b)
    row("ape_p9973_deg", lambda a, b: 0.1 + 0.05 * b)
    w = np.linalg.norm(vec_series(rec, "plant.omega_BN_B"), axis=1)
    win = fig.get("window")
    if win is not None:
        sel = (np.asarray(t) >= win[0]) & (np.asarray(t) <= win[1])
        w_p = float(np.percentile(w[sel], 99.73)) if sel.any() else 0.0
    else:
        w_p = 0.0
    row("ad_error_p9973_deg", lambda a, b: 1.2 * np.degrees(delay_steps * h * w_p) + 0.2 * b + 0.005)
    return rows


def figures_table(title, runs, master_fig):
    """Markdown table of the figures of several runs next to the master's."""
    keys = ["detumble_time_s", "handover_time_s", "ape_p9973_deg", "ad_error_p9973_deg"]
    out = [f"### {title}", "", "| run | " + " | ".join(keys) + " |", "|---" * (len(keys) + 1) + "|"]

    def f(x):
        return "—" if x is None else f"{x:.6g}"

    out.append("| master `adcs` | " + " | ".join(f(master_fig.get(k)) for k in keys) + " |")
    for name, fig in runs.items():
        out.append(f"| {name} | " + " | ".join(f(fig.get(k)) for k in keys) + " |")
    return "\n".join(out) + "\n"
