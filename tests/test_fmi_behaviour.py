"""FMI 2.0 behaviour every unit shares (the export layer), checked through fmpy on the
packaged FMUs: validation, call sequence, value references, bad values, independence of
instances and threads, FMU states, reset, memory. Each unit is driven with its default
parameters and inputs."""

import ctypes
import os
import subprocess
import sys
import threading

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import ROOT, UNITS, Unit, fmu_path, rss_bytes

pytestmark = pytest.mark.parametrize("unit", UNITS)


def outputs(u):
    return [v.name for v in u.md.modelVariables if v.causality == "output"]


def snapshot(u):
    """All outputs as one float vector (booleans and integers as floats)."""
    vals = []
    for name in outputs(u):
        vals.append(float(u.get(name)))
    return np.array(vals)


def run(u, steps, h=0.1):
    for _ in range(steps):
        u.step(h)
    return snapshot(u)


def test_validate_fmu_reports_no_problem(unit):
    problems = validate_fmu(fmu_path(unit))
    assert problems == [], problems


def test_fmutool_check_passes(unit):
    exe = ROOT / ".venv" / "bin" / "fmutool"
    r = subprocess.run([str(exe), "-input", fmu_path(unit), "-check"], capture_output=True, text=True)
    text = r.stdout + r.stderr
    assert r.returncode == 0, text
    assert not [l for l in text.splitlines() if l.startswith(("ERROR", "WARNING"))], text
    assert "compliant with FMI-2.0" in text and "No semantic error" in text, text


def test_committed_model_description_is_the_packaged_one(unit):
    import zipfile

    with zipfile.ZipFile(fmu_path(unit)) as z:
        packaged = z.read("modelDescription.xml").decode()
    committed = (ROOT / "modelDescriptions" / f"{unit}.xml").read_text()
    assert packaged == committed


def test_every_real_has_a_unit_and_every_variable_a_description(unit):
    u = Unit(unit)
    try:
        for v in u.md.modelVariables:
            assert v.description, v.name
            if v.type == "Real":
                assert v.unit, v.name
    finally:
        u.free()


def test_wrong_call_order_is_an_error_with_a_message(unit):
    u = Unit(unit)
    try:
        with pytest.raises(FMICallException):
            u.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
        assert "illegal call sequence" in u.log_text()
        assert "Instantiated" in u.log_text()
    finally:
        u.slave.freeInstance()


def test_exit_before_enter_is_refused(unit):
    u = Unit(unit)
    try:
        with pytest.raises(FMICallException):
            u.slave.exitInitializationMode()
        assert "fmi2ExitInitializationMode" in u.log_text()
    finally:
        u.slave.freeInstance()


def test_unknown_value_reference_is_an_error(unit):
    u = Unit(unit).init()
    try:
        with pytest.raises(FMICallException):
            u.slave.getReal([999999])
        assert "unknown value reference 999999" in u.log_text()
    finally:
        u.free()


def test_wrong_type_of_value_reference_is_an_error(unit):
    u = Unit(unit).init()
    try:
        real_vr = next(v.valueReference for v in u.md.modelVariables if v.type == "Real")
        with pytest.raises(FMICallException):
            u.slave.getInteger([real_vr])
        assert "not a Integer variable" in u.log_text()
    finally:
        u.free()


def test_nan_is_refused_with_the_variable_name(unit):
    u = Unit(unit)
    try:
        name = next(v.name for v in u.md.modelVariables if v.type == "Real" and v.causality in ("input", "parameter"))
        u.slave.setupExperiment()
        with pytest.raises(FMICallException):
            u.slave.setReal([u.vr[name]], [float("nan")])
        text = u.log_text()
        assert name in text and "nan" in text.lower() and "finite" in text
    finally:
        u.slave.freeInstance()


def test_setting_an_output_is_refused(unit):
    u = Unit(unit).init()
    try:
        out = next(v for v in u.md.modelVariables if v.causality == "output" and v.type == "Real")
        with pytest.raises(FMICallException):
            u.slave.setReal([out.valueReference], [1.0])
        assert out.name in u.log_text()
    finally:
        u.free()


def test_setting_a_parameter_after_initialisation_is_refused(unit):
    u = Unit(unit).init()
    try:
        par = next(v for v in u.md.modelVariables if v.causality == "parameter" and v.type == "Real")
        with pytest.raises(FMICallException):
            u.slave.setReal([par.valueReference], [float(par.start)])
        assert "only before fmi2ExitInitializationMode" in u.log_text()
    finally:
        u.free()


def test_communication_point_mismatch_is_logged_with_both_values(unit):
    u = Unit(unit).init()
    try:
        u.step(0.1)
        with pytest.raises(FMICallException):
            u.slave.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.1)
        assert "expected currentCommunicationPoint = 0.1" in u.log_text()
        assert "but was 0.5" in u.log_text()
    finally:
        u.slave.freeInstance()


def test_non_positive_step_is_refused(unit):
    u = Unit(unit).init()
    try:
        with pytest.raises(FMICallException):
            u.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=-0.1)
        assert "communicationStepSize" in u.log_text()
    finally:
        u.slave.freeInstance()


def test_wrong_guid_is_refused(unit):
    from conftest import unzipped
    from fmpy.fmi2 import FMU2Slave

    u = Unit(unit)
    u.free()
    s = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped(unit),
                  modelIdentifier=unit, instanceName="wrong")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate()
    s.freeLibrary()


def test_outputs_are_valid_right_after_initialisation(unit):
    u = Unit(unit).init()
    try:
        assert np.all(np.isfinite(snapshot(u)))
    finally:
        u.free()


def test_two_instances_are_independent(unit):
    a = Unit(unit, "a").init()
    b = Unit(unit, "b").init()
    ref = Unit(unit, "ref").init()
    try:
        for _ in range(20):
            a.step(0.1)
        expected = run(ref, 20)
        # b only starts after a has run: a must not have disturbed it
        got_b = run(b, 20)
        np.testing.assert_array_equal(got_b, expected)
        np.testing.assert_array_equal(snapshot(a), expected)
    finally:
        for u in (a, b, ref):
            u.free()


def test_instances_created_on_one_thread_are_stepped_and_freed_on_others(unit):
    units = [Unit(unit, f"t{k}").init() for k in range(4)]
    results = [None] * 4
    errors = []

    def work(k):
        try:
            results[k] = run(units[k], 50)
            units[k].free()
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for k in range(1, 4):
        np.testing.assert_array_equal(results[k], results[0])


def test_fmu_state_round_trip_continues_bit_identically(unit):
    u = Unit(unit).init()
    try:
        run(u, 10)
        t0 = u.time
        state = u.slave.getFMUstate()
        first = run(u, 15)
        u.slave.setFMUstate(state)
        u.time = t0
        again = run(u, 15)
        np.testing.assert_array_equal(first, again)
        u.slave.freeFMUstate(state)
    finally:
        u.free()


def test_serialized_state_restores_in_another_instance(unit):
    a = Unit(unit, "a").init()
    b = Unit(unit, "b")
    try:
        run(a, 10)
        t0 = a.time
        s = a.slave.getFMUstate()
        data = a.slave.serializeFMUstate(s)
        a.slave.freeFMUstate(s)
        expected = run(a, 15)
        s2 = b.slave.deSerializeFMUstate(data)
        b.slave.setFMUstate(s2)
        b.slave.freeFMUstate(s2)
        b.time = t0
        np.testing.assert_array_equal(run(b, 15), expected)
    finally:
        a.free()
        b.free()


def test_serialized_state_restores_in_another_process(unit, tmpdir_path):
    a = Unit(unit).init()
    try:
        run(a, 10)
        t0 = a.time
        s = a.slave.getFMUstate()
        data = bytes(a.slave.serializeFMUstate(s))
        a.slave.freeFMUstate(s)
        expected = run(a, 15)
    finally:
        a.free()
    (tmpdir_path / "state.bin").write_bytes(data)
    script = f"""
import sys, numpy as np
sys.path.insert(0, {str(ROOT / 'tests')!r})
from conftest import Unit
from test_fmi_behaviour import run
b = Unit({unit!r})
s = b.slave.deSerializeFMUstate(open({str(tmpdir_path / 'state.bin')!r}, 'rb').read())
b.slave.setFMUstate(s)
b.time = {t0!r}
np.save({str(tmpdir_path / 'out.npy')!r}, run(b, 15))
b.free()
"""
    # TMPDIR: the second process unzips the FMU into this test's directory, removed after it.
    env = {**os.environ, "TMPDIR": str(tmpdir_path)}
    subprocess.run([sys.executable, "-c", script], check=True, cwd=str(ROOT / "tests"), env=env)
    np.testing.assert_array_equal(np.load(tmpdir_path / "out.npy"), expected)


def test_corrupt_serialized_state_is_refused(unit):
    u = Unit(unit).init()
    try:
        with pytest.raises(FMICallException):
            u.slave.deSerializeFMUstate(b"not a state at all")
        assert "not a serialised FMU state" in u.log_text()
    finally:
        u.slave.freeInstance()


def test_altered_serialized_state_is_refused(unit):
    """Serialised state format 2 carries a CRC-32 of its payload (fmus/fmi2/src/instance.rs): any
    altered, cut or appended byte is refused with fmi2Error and a message naming the checksums,
    where format 1 restored a state whose state byte had been rewritten. The unaltered bytes
    still restore."""
    u = Unit(unit).init()
    try:
        run(u, 3)
        s = u.slave.getFMUstate()
        data = bytes(u.slave.serializeFMUstate(s))
        u.slave.freeFMUstate(s)
        assert data[:8] == b"ADCSST\x00\x01" and data[8:10] == (3).to_bytes(2, "little")
        for bad in (data[:-1] + bytes([data[-1] ^ 1]), data[:40] + bytes([data[40] ^ 0x80]) + data[41:],
                    data + b"\x00", data[:-3]):
            with pytest.raises(FMICallException):
                u.slave.deSerializeFMUstate(bad)
            assert "CRC-32" in u.log_text(), u.log_text()
        u.slave.freeFMUstate(u.slave.deSerializeFMUstate(data))
    finally:
        u.slave.freeInstance()


def test_another_units_instance_is_refused(unit):
    """An instance of another of our units has the same magic; each instance also carries its
    unit's type tag, so handing it to this unit's fmi2DoStep / fmi2GetReal gives fmi2Error (3),
    no crash, and both instances go on working."""
    other = UNITS[(UNITS.index(unit) + 1) % len(UNITS)]
    a, b = Unit(unit).init(), Unit(other).init()
    try:
        status = a.slave.dll.fmi2DoStep(ctypes.c_void_p(b.slave.component), ctypes.c_double(0.0),
                                        ctypes.c_double(0.1), ctypes.c_int(1))
        assert status == 3
        vr = (ctypes.c_uint * 1)(0)
        out = (ctypes.c_double * 1)()
        assert a.slave.dll.fmi2GetReal(ctypes.c_void_p(b.slave.component), vr, ctypes.c_size_t(1), out) == 3
        run(a, 2)
        run(b, 2)
    finally:
        a.free()
        b.free()


def test_reset_returns_to_the_fresh_instance(unit):
    u = Unit(unit).init()
    try:
        first = run(u, 20)
        u.slave.reset()
        u.init()
        np.testing.assert_array_equal(run(u, 20), first)
    finally:
        u.free()


def test_variable_steps_and_slivers_are_accepted(unit):
    u = Unit(unit).init()
    try:
        for h in [0.1, 0.05, 1e-16, 0.0537, 0.3, 1e-16, 0.0463]:
            u.step(h)
        assert np.all(np.isfinite(snapshot(u)))
    finally:
        u.free()


def test_debug_logging_categories(unit):
    u = Unit(unit)
    try:
        u.slave.setDebugLogging(True, ["logCalls"])
        u.init()
        assert any(c == "logCalls" for _, c, _ in u.messages)
        with pytest.raises(FMICallException):
            u.slave.setDebugLogging(True, ["noSuchCategory"])
        assert "unknown log category" in u.log_text()
    finally:
        u.slave.freeInstance()


def test_thousand_instantiate_free_cycles_do_not_grow_memory(unit):
    from conftest import unzipped
    from fmpy.fmi2 import FMU2Slave

    probe = Unit(unit)  # freed at once: its logger must not stay behind fmpy's log proxy
    md_guid = probe.md.guid
    probe.free()

    def cycle(n):
        s = FMU2Slave(guid=md_guid, unzipDirectory=unzipped(unit), modelIdentifier=unit, instanceName="m")
        for _ in range(n):
            s.instantiate()
            s.setupExperiment()
            s.enterInitializationMode()
            s.exitInitializationMode()
            s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
            s.fmi2FreeInstance(s.component)
        s.freeLibrary()

    cycle(100)  # warm-up: allocator pools, library load
    before = rss_bytes()
    cycle(1000)
    grown = rss_bytes() - before
    assert grown < 8 * 1024 * 1024, f"RSS grew by {grown / 1e6:.1f} MB over 1000 cycles"
