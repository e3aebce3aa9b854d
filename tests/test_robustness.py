"""Issue 15, the export layer's part: each reproduction of the issue against the packaged FMUs
(target/fmu). Truth: the issue's reproductions and the FMI 2.0 standard (a refused call answers
fmi2Error and logs why; freeing an instance frees all memory the FMU allocated for it)."""

import ctypes
import math
import struct
import zlib

import pytest
from fmpy.fmi1 import FMICallException

from conftest import UNITS, Unit, rss_bytes

def crc_fixed(data: bytes) -> bytes:
    """The state with its CRC-32 (bytes 10..14, over the payload after byte 14) recomputed."""
    return data[:10] + struct.pack("<I", zlib.crc32(data[14:]) & 0xFFFFFFFF) + data[14:]


def test_a_forged_sensors_state_with_a_valid_checksum_is_refused():
    """The issue's reproduction: a serialised sensors state with `mag_period` (a double at byte
    1197, the magnetometer's sample clock; 952 before issue 17 added variables) changed to -0.1 and the CRC-32 recomputed. Accepted
    before, and fmi2DoStep then never returned; now fmi2DeSerializeFMUstate refuses it, and
    the instance is in the error state."""
    u = Unit("adcs_sensors", logging_on=True)
    try:
        u.init()
        u.step(0.1)
        s = u.slave.getFMUstate()
        data = bytes(u.slave.serializeFMUstate(s))
        assert struct.unpack("<d", data[1197:1205]) == (0.1,), "the layout of the state changed: update the offset"
        forged = crc_fixed(data[:1197] + struct.pack("<d", -0.1) + data[1205:])
        with pytest.raises(FMICallException):
            u.slave.deSerializeFMUstate(forged)
        assert "fmi2DeSerializeFMUstate: state refused" in u.log_text(), u.log_text()
        u.slave.freeFMUstate(s)
    finally:
        u.free()


def test_a_forged_sensors_clock_start_is_refused():
    """A serialised sensors state whose sample clocks start 1e5 s earlier (each double equal to
    the start time moved in turn, CRC-32 recomputed): accepted before, and the next step then
    took the 1e6 samples since that start (1e8 s: minutes); now each is refused by the sensors'
    check of a restored state (the clocks are compared with the start time and the parameters),
    and an unaltered state still restores."""
    t0 = 123.456
    u = Unit("adcs_sensors", logging_on=True)
    try:
        u.init(start=t0)
        u.step(0.1)
        s = u.slave.getFMUstate()
        data = bytes(u.slave.serializeFMUstate(s))
        u.slave.freeFMUstate(s)
        start = struct.pack("<d", t0)
        at = [k for k in range(14, len(data) - 7) if data[k : k + 8] == start]
        assert len(at) >= 3, f"the start time and the two clocks' starts: found at {at}"
        for k in at:
            forged = crc_fixed(data[:k] + struct.pack("<d", t0 - 1e5) + data[k + 8 :])
            v = Unit("adcs_sensors", logging_on=True)
            try:
                v.init(start=t0)
                with pytest.raises(FMICallException):
                    v.slave.deSerializeFMUstate(forged)
                assert "state refused" in v.log_text(), v.log_text()
            finally:
                v.free()
        good = u.slave.deSerializeFMUstate(data)
        u.slave.setFMUstate(good)
        u.slave.freeFMUstate(good)
        u.step(0.1)
    finally:
        u.free()


@pytest.mark.parametrize("unit", ["adcs_plant", "adcs_gnc"])
def test_a_forged_model_state_of_plant_and_gnc_is_refused(unit):
    """The plant's and the GNC's restored states are checked against their parameters (issue 15:
    other forged states gave NaN outputs): a state whose every copy of the step-size-independent
    double `mtq_max` (the unit's parameter and its copy inside the model) is altered in the
    model part only is refused; the unaltered state restores."""
    u = Unit(unit, logging_on=True)
    try:
        u.init()
        u.step(0.1)
        s = u.slave.getFMUstate()
        data = bytes(u.slave.serializeFMUstate(s))
        u.slave.freeFMUstate(s)
        value = struct.pack("<d", u.get("mtq_max"))
        at = [k for k in range(14, len(data) - 7) if data[k : k + 8] == value]
        assert len(at) >= 2, f"mtq_max in the values and in the model: found at {at}"
        k = at[-1]  # the model's copy comes after the values
        forged = crc_fixed(data[:k] + struct.pack("<d", 0.5 * u.get("mtq_max")) + data[k + 8 :])
        with pytest.raises(FMICallException):
            u.slave.deSerializeFMUstate(forged)
        assert "state refused" in u.log_text() and "differ" in u.log_text(), u.log_text()
    finally:
        u.free()
    u = Unit(unit)
    try:
        u.init()
        u.step(0.1)
        good = u.slave.deSerializeFMUstate(data)
        u.slave.setFMUstate(good)
        u.slave.freeFMUstate(good)
        u.step(0.1)
    finally:
        u.free()


@pytest.mark.parametrize("unit", UNITS)
def test_a_start_time_beyond_1e8_s_is_refused(unit):
    """startTime = 1e22 made the sensors' fmi2ExitInitializationMode run 13.7 s; every unit now
    refuses |startTime| or |stopTime| > 1e8 s in fmi2SetupExperiment, with the reason."""
    for start, stop in ((1e22, None), (-1e9, None), (0.0, 1e300)):
        u = Unit(unit, logging_on=True)
        try:
            with pytest.raises(FMICallException):
                u.slave.setupExperiment(startTime=start, stopTime=stop)
            assert "must be <= 1e8 s" in u.log_text(), u.log_text()
        finally:
            u.free()
    u = Unit(unit)
    try:
        u.init(start=1e8)
        u.step(0.1)
    finally:
        u.free()


@pytest.mark.parametrize("unit", UNITS)
def test_free_instance_frees_the_states_the_importer_did_not_free(unit):
    """1000 x {instantiate, initialise, fmi2GetFMUstate, fmi2FreeInstance} grew the resident
    memory by 2-4 MB. With 8 states a cycle the build before grew by 20 MB or more; now by less
    than 4 MB (the FMU states go with their instance; the rest is fmpy's and the allocator's)."""
    def cycles(n):
        for _ in range(n):
            u = Unit(unit)
            u.init()
            for _ in range(8):
                u.slave.getFMUstate()
            u.slave.freeInstance()

    cycles(100)  # warm-up: allocator pools, fmpy's caches
    before = rss_bytes()
    cycles(1000)
    grown = rss_bytes() - before
    assert grown < 4_000_000, f"resident memory grew by {grown / 1e6:.1f} MB"


def test_booleans_other_than_0_and_1_are_refused():
    """fmi2SetBoolean with 2, -1 or 255 was taken as true; now refused with a message."""
    for x in (2, -1, 255):
        u = Unit("adcs_gnc", logging_on=True)
        try:
            vr = (ctypes.c_uint * 1)(u.vr["mag_valid"])
            val = (ctypes.c_int * 1)(x)
            with pytest.raises(FMICallException, match="status 3"):
                u.slave.fmi2SetBoolean(u.slave.component, vr, 1, val)
            assert f'"mag_valid" = {x} refused' in u.log_text(), u.log_text()
        finally:
            u.free()


def test_no_set_fmu_state_prior_other_than_0_and_1_is_refused():
    u = Unit("adcs_plant")
    try:
        u.init()
        with pytest.raises(FMICallException):
            u.slave.doStep(0.0, 0.1, noSetFMUStatePriorToCurrentPoint=2)
    finally:
        u.free()


def test_status_functions_answer_error_in_the_error_state():
    """fmi2Get{Real,Integer,Boolean,String}Status answered fmi2OK in the error state."""
    u = Unit("adcs_plant")
    try:
        u.init()
        with pytest.raises(FMICallException):
            u.slave.doStep(0.0, -1.0)  # the error state
        c = u.slave.component
        r, i, b = ctypes.c_double(), ctypes.c_int(), ctypes.c_int()
        s = ctypes.c_char_p()
        for f, kind, out in ((u.slave.fmi2GetRealStatus, 2, r), (u.slave.fmi2GetBooleanStatus, 3, b),
                             (u.slave.fmi2GetIntegerStatus, 0, i), (u.slave.fmi2GetStringStatus, 0, s)):
            with pytest.raises(FMICallException, match=r"status 3 \(error\)"):
                f(c, kind, ctypes.byref(out))
    finally:
        u.free()


def test_no_nan_output_is_answered_ok_after_a_wild_initial_rate():
    """The plant with omega0_BN_B[1] = 50 rad/s gave A_BN[1,1] = NaN with fmi2OK three steps
    later. Now either the value is refused at once or no step answers fmi2OK with a non-finite
    output (the step that would answers fmi2Error and names the output)."""
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        try:
            u.set("omega0_BN_B[1]", 50.0)
        except FMICallException:
            return  # refused as implausible (the bounds' part of issue 15)
        u.slave.enterInitializationMode()
        u.slave.exitInitializationMode()
        outs = [v.valueReference for v in u.md.modelVariables if v.causality == "output" and v.type == "Real"]
        for k in range(20):
            try:
                u.slave.doStep(0.1 * k, 0.1)
            except FMICallException:
                assert "not finite); the unit stops" in u.log_text() or "refused" in u.log_text(), u.log_text()
                return
            assert all(math.isfinite(x) for x in u.slave.getReal(outs)), k
    finally:
        u.free()


def test_messages_print_huge_doubles_short_and_log_calls_have_arguments():
    """1e308 and 5e-324 were printed with 300 digits; logCalls logged names only."""
    u = Unit("adcs_plant", logging_on=True)
    try:
        with pytest.raises(FMICallException):
            u.set("orbit_e", -1e308)
        assert '"orbit_e" = -1e308' in u.log_text(), u.log_text()
        assert max(len(m) for _, _, m in u.messages) < 400
    finally:
        u.free()
    # a value within the declared range that the unit's own check refuses: the unit's message
    # printed 5e-324 with 324 digits (431 characters)
    u = Unit("adcs_sensors", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        u.set("mag_resolution", 5e-324)
        u.slave.enterInitializationMode()
        with pytest.raises(FMICallException):
            u.slave.exitInitializationMode()
        assert "mag_resolution = 5e-324 is refused" in u.log_text(), u.log_text()
        assert max(len(m) for _, _, m in u.messages) < 200, u.log_text()
    finally:
        u.free()
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.init()
        u.step(0.1)
        assert "fmi2DoStep(currentCommunicationPoint = 0, communicationStepSize = 0.1" in u.log_text()
        assert f"fmi2GetReal(nvr = 1, vr = [{u.vr['A_BN[1,1]']}])" in (u.get("A_BN[1,1]"), u.log_text())[1]
    finally:
        u.free()


@pytest.mark.parametrize("unit", UNITS)
def test_a_step_just_before_the_start_time_gives_a_state_that_restores(unit):
    """Found by the fuzz harness: fmi2DoStep accepts a communication point within 1e-9 s of the
    instance's time, so t = -9.3e-10 s with h = 1e-16 s left the time before startTime = 0 and the
    state taken then was refused by fmi2SetFMUstate. Now such a state restores, and a point more
    than the tolerance before startTime is refused (so tiny steps cannot walk the time back)."""
    u = Unit(unit, logging_on=True)
    try:
        u.init()
        u.slave.doStep(currentCommunicationPoint=-9.3e-10, communicationStepSize=1e-16)
        s = u.slave.getFMUstate()
        u.slave.setFMUstate(s)
        u.slave.freeFMUstate(s)
        with pytest.raises(FMICallException):
            u.slave.doStep(currentCommunicationPoint=-1.8e-9, communicationStepSize=1e-16)
        assert "before startTime" in u.log_text(), u.log_text()
    finally:
        u.free()
