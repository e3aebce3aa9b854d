"""Plausibility bounds (issue 15): the values of the robustness campaign that the units accepted
and then answered with NaN or ±inf under fmi2OK, each refused with fmi2Error and a message
naming the variable, through the packaged FMUs in fmpy. Most are refused at the fmi2SetReal
(the declared min/max of the model description), the rest at fmi2ExitInitializationMode (the
physics' validation: bounds that are not a min/max, e.g. "0 or >= 1e-12 T").

Against the FMUs of an earlier build: ADCS_FMU_DIR=/path/to/fmus pytest tests/test_bounds.py."""

import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import UNITS, Unit, fmu_path

FMI2_ERROR = 3
DBL_MAX = sys.float_info.max


def refused(unit, fragments, **params):
    """`params` are refused with fmi2Error (at the set or at fmi2ExitInitializationMode) and
    one logged error holds every fragment."""
    u = Unit(unit)
    try:
        with pytest.raises(FMICallException) as exc:
            u.init(**params)
        assert exc.value.status == FMI2_ERROR, exc.value
        errors = [m for s, _, m in u.messages if s == FMI2_ERROR]
        assert any(all(f in m for f in fragments) for m in errors), (fragments, u.log_text())
    finally:
        u.free()


# ----------------------------------------------------------------------------- plant

def test_plant_fast_initial_rate_is_refused_at_set():
    """Issue 15: omega0_BN_B[2] = 50 rad/s was accepted and A_BN[1,1] was NaN three 0.1 s steps
    later, with fmi2OK. Now refused at the set, the message with the variable, value and range."""
    refused("adcs_plant", ['"omega0_BN_B[2]" = 50', "allowed range is [-20, 20]"], **{"omega0_BN_B[2]": 50.0})


def test_plant_initial_rate_beyond_one_rk4_step_is_refused():
    """Within the per-axis bound, but 15 rad/s turns the body 1.5 rad per internal step of
    h_max_internal = 0.1 s (allowed 1 rad); accepted with h_max_internal = 0.05 s."""
    refused("adcs_plant", ["omega0_BN_B", "h_max_internal", "1.5e0 rad"], omega0_BN_B=[0.0, 15.0, 0.0])
    u = Unit("adcs_plant").init(omega0_BN_B=[0.0, 15.0, 0.0], h_max_internal=0.05)
    try:
        for _ in range(3):
            u.step(0.1)
        assert np.all(np.isfinite(u.get("A_BN")))
    finally:
        u.free()


@pytest.mark.parametrize("name, value", [
    ("J[1,1]", DBL_MAX),
    ("J[1,1]", -DBL_MAX),
    ("J[2,3]", 1e300),
    ("m_res_B[1]", 1e10),
    ("m_res_B[3]", -1e10),
    ("field_g10", -1e15),
    ("field_g11", 1e15),
    ("field_h11", 1e15),
    ("h_max_internal", 1e-9),
])
def test_plant_implausible_values_are_refused(name, value):
    """Issue 15: J[1,1] = ±DBL_MAX was accepted (the positive-definite check overflowed), and
    m_res_B >= 1e10, field coefficients ~ ±1e15, h_max_internal = 1e-9 (1e8 internal steps in
    one 0.1 s step, ~70 s) too."""
    refused("adcs_plant", [f'"{name}"', "allowed range"], **{name: value})


def test_plant_step_work_is_capped():
    """Issue 15: one fmi2DoStep ran up to 1e8 internal steps (~70 s) before the cap. The cap
    is now 1e6 internal steps (0.4-0.55 us each in the seed's world, about 1 us with IGRF-14, on
    the reference machine: a second at most): with the smallest h_max_internal (1e-6 s) a 1 s
    step (1e6 internal steps) is accepted; a 1.5 s step is refused with fmi2Error and the message
    of the cap, and the instance is left in error. (No wall-time assertion: speed is the
    benchmarks' to measure; the cap is what bounds the work.)"""
    u = Unit("adcs_plant").init(h_max_internal=1e-6)
    try:
        u.step(1.0)
        assert np.all(np.isfinite(u.get("A_BN")))
        with pytest.raises(FMICallException) as exc:
            u.step(1.5)
        assert exc.value.status == FMI2_ERROR
        assert any("internal steps" in m and "at most 1e6" in m for s, _, m in u.messages if s == FMI2_ERROR), u.log_text()
    finally:
        u.free()


def test_gnc_step_work_is_capped():
    """Found by the C-API fuzz harness (ADCS_FUZZ_EXTREME): once its MEKF ran, one fmi2DoStep of
    1e300 s hung the GNC (ceil(h / 0.1 s) propagation sub-steps). A step is now capped at 1e6
    sub-steps (h <= 1e5 s): 1e300 s and 2e5 s are refused with fmi2Error and a message naming
    communicationStepSize and the limit; 1e4 s (1e5 sub-steps) is accepted."""
    stars = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.6, 0.8, 0]])
    inputs = dict(st_n=4, st_s=stars, st_v=stars, st_seq=1, mag_b=[2e-5, -1e-5, 3e-5], mag_valid=True, mag_seq=1)
    for h in (1e300, 2e5):
        u = Unit("adcs_gnc").init(**inputs)
        try:
            assert u.get("mekf_initialised") == 1.0
            with pytest.raises(FMICallException) as exc:
                u.step(h)
            assert exc.value.status == FMI2_ERROR
            assert any("communicationStepSize" in m and "at most 1e6" in m for s, _, m in u.messages if s == FMI2_ERROR), \
                u.log_text()
        finally:
            u.free()
    u = Unit("adcs_gnc").init(**inputs)
    try:
        u.step(1e4)
        assert np.all(np.isfinite(u.get("A_BN_est")))
    finally:
        u.free()


def test_plant_largest_dispersed_values_are_accepted():
    """The default campaign (master/systems/campaign.toml) draws tip-off rates up to
    0.13856 rad/s in any direction, principal moments within ±10 %, m_res_B in
    [-0.05, 0.2] A m², limits within ±5 %: its extremes are inside the bounds."""
    w = 0.13856406460551018 * np.array([0.0, 1.0, 0.0])
    u = Unit("adcs_plant").init(omega0_BN_B=w, J=np.diag([62.46, 81.04, 62.45]) * 1.1,
                                m_res_B=[0.15, -0.05, 0.2], mtq_max=30 * 1.05, rw_torque_max=26.5e-3 * 1.05,
                                rw_h_max=18 * 1.05)
    u.step(0.1)
    u.free()


# ----------------------------------------------------------------------------- sensors

@pytest.mark.parametrize("name, value, fragments", [
    ("mag_resolution", 5e-324, ["mag_resolution", "1e-12 T"]),
    ("mag_pink_noise", DBL_MAX, ['"mag_pink_noise"', "allowed range"]),
    ("mag_bias_random_walk", DBL_MAX, ['"mag_bias_random_walk"', "allowed range"]),
    ("mag_noise_density", 1.0, ['"mag_noise_density"', "allowed range"]),
    ("mag_range", 1e-300, ['"mag_range"', "allowed range"]),
])
def test_sensors_implausible_values_are_refused(name, value, fragments):
    """Issue 15: mag_resolution = 5e-324 gave mag_b = ±inf with mag_valid true,
    mag_pink_noise = DBL_MAX NaN at once, mag_bias_random_walk = DBL_MAX NaN after 491 steps."""
    refused("adcs_sensors", fragments, **{name: value})


# ----------------------------------------------------------------------------- GNC

@pytest.mark.parametrize("name, value", [
    ("J[1,1]", 1e15),
    ("J[3,3]", DBL_MAX),
    ("mekf_q_rate", 1e15),
    ("mekf_q_att", 1e15),
    ("mekf_p0_att", 1e30),
    ("mekf_p0_rate", 1e30),
    ("field_g10", 1e15),
])
def test_gnc_implausible_values_are_refused(name, value):
    """Issue 15: J or mekf_q_rate >= 1e15, or mekf_p0_* >= 1e30, poisoned the MEKF with NaN for
    good under fmi2OK."""
    refused("adcs_gnc", [f'"{name}"', "allowed range"], **{name: value})


# ----------------------------------------------------------------------------- every unit

@pytest.mark.parametrize("unit", UNITS)
def test_every_start_value_is_inside_its_bounds(unit):
    """The defaults stay valid: every start value of the packaged model description lies in
    its declared [min, max]."""
    with zipfile.ZipFile(fmu_path(unit)) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    bounded = 0
    for sv in root.iter("ScalarVariable"):
        for t in sv:
            if "start" in t.attrib and ("min" in t.attrib or "max" in t.attrib):
                x = float(t.attrib["start"])
                assert float(t.attrib.get("min", "-inf")) <= x <= float(t.attrib.get("max", "inf")), sv.attrib["name"]
                bounded += 1
    assert bounded > 0
