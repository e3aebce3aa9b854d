"""The GNC's onboard copies of the plant's world models (issue 16): `epoch_jd`,
`earth_orientation`, `field_degree` and `field_model` = 2 (IGRF-14), through fmpy on the packaged
target/fmu/adcs_gnc.fmu.

Source of truth for the field: the plant FMU itself (adcs_plant with the same world outputs the
true field b_N at its r_N; its IGRF and IERS Earth are tested against ppigrf and ERFA in
test_plant_world.py). The GNC is fed that field, seen from a fixed known attitude, with exact
stars: with the same models onboard the MEKF finds nothing to reject and keeps the attitude; the
seed's dipole onboard disagrees with that field by degrees, which the MEKF's innovation gate
rejects (the test can fail). The refusals mirror the plant's (test_plant_world.py).
"""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2True

from conftest import Unit, principal_angle

H = 1.0  # s, communication step of these runs
FMI2_OK, FMI2_WARNING, FMI2_ERROR = 0, 1, 3
REAL_WORLD = dict(field_model=2, earth_orientation=1)  # the defaults, spelled out
# The plant's truth without the field no model has (the MEKF's 5 nT would gate its 30 nT now and
# then): the onboard IGRF is then exactly the truth's model.
PLANT_WORLD = dict(REAL_WORLD, field_unmodelled_sigma=0.0)
SEED_ONBOARD = dict(field_model=1, earth_orientation=0)  # the seed's tilted dipole on the seed's Earth


def plant_field(world, steps):
    """r_N and the true b_N of the plant in `world` at t = 0, H, ..., steps H."""
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.init(**world)
        r, b = [u.get("r_N")], [u.get("b_N")]
        for _ in range(steps):
            u.step(H)
            r.append(u.get("r_N"))
            b.append(u.get("b_N"))
        return np.array(r), np.array(b)
    finally:
        u.free()


def rot(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def inputs(a_bn, v_n, r_n, b_n, seq):
    s = np.zeros((4, 3))
    s[:3] = (a_bn @ v_n.T).T
    v = np.zeros((4, 3))
    v[:3] = v_n
    return dict(mag_b=a_bn @ b_n, mag_valid=1, mag_seq=seq, st_n=3, st_s=s, st_v=v, st_seq=seq, r_N=r_n, h_rw=0.0)


def fly_gnc(onboard, r, b):
    """The GNC (`onboard` world) at rest at a fixed attitude, fed exact stars and the plant's
    field; actuators made negligible so that the still truth is what the MEKF's model expects.
    Returns (statuses, warnings, attitude error at the end [rad], unit's log)."""
    a_bn = rot([0.3, -0.5, 0.8], 0.7)
    v_n = np.array([[1.0, 0.2, 0.1], [-0.2, 1.0, 0.3], [0.1, -0.3, 1.0]])
    v_n /= np.linalg.norm(v_n, axis=1)[:, None]
    u = Unit("adcs_gnc", logging_on=True)
    try:
        params = dict(mag_sigma=5e-9, mtq_max=1e-9, rw_torque_max=1e-12, **onboard)
        u.init(**params, **inputs(a_bn, v_n, r[0], b[0], 1))
        statuses = []
        for k in range(1, len(r)):
            for name, val in inputs(a_bn, v_n, r[k], b[k], k + 1).items():
                u.set(name, val)
            statuses.append(u.slave.fmi2DoStep(u.slave.component, u.time, H, fmi2True))
            u.time += H
        err = principal_angle(u.get("A_BN_est"), a_bn)
        warns = [m for s, _, m in u.messages if s == FMI2_WARNING]
        assert not [m for s, _, m in u.messages if s == FMI2_ERROR], u.log_text()
        return statuses, warns, err, u.log_text()
    finally:
        u.free()


def test_igrf_on_the_iers_earth_onboard_matches_the_plant_world():
    """field_model = 2, earth_orientation = 1 on both sides: the GNC initialises and steps (all
    fmi2OK), no magnetometer sample is rejected over 60 s and the attitude is kept within 20"
    (exact stars at 10" assumed); the seed's dipole onboard in the same world has its samples
    rejected by the innovation gate (NIS gate 1000 on 5 nT)."""
    r, b = plant_field(PLANT_WORLD, 60)
    statuses, warns, err, log = fly_gnc(REAL_WORLD, r, b)
    assert all(s == FMI2_OK for s in statuses), log
    assert not [w for w in warns if "innovation gate" in w], log
    assert err < 20 * np.pi / (180 * 3600), err
    _, warns_dipole, _, log = fly_gnc(SEED_ONBOARD, r, b)
    assert [w for w in warns_dipole if "magnetometer sample rejected" in w], log


def test_the_default_onboard_world_is_the_plants_default_world():
    """The new rows' start values (modelDescription) are the plant's defaults, the real world
    (ICD: onboard copies; MISSION.md "The real environment": IGRF-14 to degree 13 on the IERS
    Earth at 2025-12-25 00:00 UTC)."""
    gnc, plant = Unit("adcs_gnc"), Unit("adcs_plant")
    try:
        want = dict(field_model=2, earth_orientation=1, field_degree=13, epoch_jd=2461034.5)
        for name, start in want.items():
            assert float(gnc.var[name].start) == start, name
            assert float(plant.var[name].start) == start, name
            assert gnc.var[name].causality == "parameter", name
    finally:
        gnc.free()
        plant.free()


@pytest.mark.parametrize(
    "name, value, words",
    [
        ("field_degree", 0, ["field_degree", "0"]),
        ("field_degree", 14, ["field_degree", "14"]),
        ("earth_orientation", 2, ["earth_orientation", "2"]),
        ("field_model", 3, ["field_model", "3"]),
        ("epoch_jd", 2400000.5, ["epoch_jd", "2400000.5"]),
        ("epoch_jd", 2500000.5, ["epoch_jd", "2500000.5"]),
    ],
)
def test_out_of_range_values_are_refused_by_name(name, value, words):
    """Outside the declared range: fmi2Error at fmi2Set, the message naming the variable and value."""
    u = Unit("adcs_gnc", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        with pytest.raises(FMICallException):
            u.set(name, value)
        errors = [m for s, _, m in u.messages if s == FMI2_ERROR]
        assert errors, u.log_text()
        for w in words:
            assert w in u.log_text(), u.log_text()
    finally:
        u.free()


def _init_log(params):
    """(whether initialisation failed, log) of a GNC with `params`."""
    u = Unit("adcs_gnc", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        for k, v in params.items():
            u.set(k, v)
        u.slave.enterInitializationMode()
        try:
            u.slave.exitInitializationMode()
            failed = False
        except FMICallException:
            failed = True
        return failed, u.log_text(), [s for s, _, _ in u.messages]
    finally:
        u.free()


def test_igrf_dates_warned_after_2030_and_refused_after_2035():
    """As the plant: IGRF-14 onboard in 2032 initialises with a warning, in 2038 it is refused
    at initialisation naming epoch_jd; the dipole onboard in 2038 is accepted (no IGRF date)."""
    failed, log, statuses = _init_log({"field_model": 2, "epoch_jd": 2463232.5})  # 2032-07-01
    assert not failed, log
    assert "beyond IGRF-14's definitive range" in log and FMI2_WARNING in statuses, log
    failed, log, statuses = _init_log({"field_model": 2, "epoch_jd": 2465240.5})  # 2038-01-01
    assert failed and FMI2_ERROR in statuses, log
    assert "epoch_jd" in log and "2035" in log, log
    failed, log, _ = _init_log({"field_model": 1, "epoch_jd": 2465240.5})
    assert not failed, log
    assert "IGRF" not in log, log
