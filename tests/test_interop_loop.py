"""The whole loop in independent FMI tools (issue 6): the master's default system
master/systems/adcs_default.ssd, unchanged,

- in libcosim: CosimExecution.from_ssp_file(<the SSD>, step_size=0.1 s), simulate_until;
- in fmpy: an fmpy loop driven by the SSD (interop_helpers.Ssd reads it with fmpy's own SSP
  model, fmpy.ssp.ssd; the loop takes components, sources, parameter bindings and connections
  from it), because fmpy.ssp.simulation.simulate_ssp falls short (test below, tests/INTEROP.md);
  run twice, as our master's Gauss-Seidel algorithm and as libcosim's Jacobi algorithm;

and the mission figures of each run compared with our master's (`target/release/adcs run`).
In CI the runs are 1 orbit (5677 s); scripts/interop-full-mission runs the same tests over the
3 orbits of the mission (ADCS_INTEROP_STOP_S=17030). Every run's figures and wall time are
written to out/interop/figures_<stop>.md.

What is expected, and why:
- the fmpy Gauss-Seidel loop is our master's algorithm on the same (t, h) grid: bit for bit;
- libcosim equals the fmpy Jacobi loop bit for bit (same algorithm, same grid, same
  initialisation: N rounds of set-inputs / get-outputs in initialisation mode);
- libcosim vs our master differ by the coupling: libcosim delays every connection by one step,
  our master (plant -> sensors -> GNC) none but GNC -> plant, so in libcosim the GNC sees the
  truth of two steps earlier: its attitude estimate lags by 2 h |w|, which is the whole of its
  larger determination error, and the detumbling and handover times move by a few seconds.
"""

import os
import subprocess
import sys
import time

import numpy as np
import pytest

from interop_helpers import (
    H,
    MASTER,
    ORBIT_S,
    ROOT,
    SSD,
    Ssd,
    angle_series,
    compare_figures,
    figures,
    figures_table,
    loop_fmpy,
    loop_libcosim,
    mat_series,
    repoint_fmpy_log_proxy,
    run_master,
    scenario_metrics,
    variables,
    vec_series,
)

STOP = float(os.environ.get("ADCS_INTEROP_STOP_S", ORBIT_S))
OUT = ROOT / "out" / "interop"


def default_seed():
    return int(variables("adcs_sensors")["seed"].start)


@pytest.fixture(scope="module")
def runs():
    """Every run of the loop, once per module: {name: (t, records, wall seconds)}, and the
    master's (wall, metrics.json, results.csv)."""
    OUT.mkdir(parents=True, exist_ok=True)
    ssd = Ssd(SSD)
    r = {}
    t0 = time.monotonic()
    t, rec = loop_libcosim(SSD, STOP)
    r["libcosim"] = (t, rec, time.monotonic() - t0)
    for name, scheme in (("fmpy Gauss-Seidel", "gauss-seidel"), ("fmpy Jacobi", "jacobi")):
        t0 = time.monotonic()
        t, rec = loop_fmpy(ssd, STOP, scheme)
        r[name] = (t, rec, time.monotonic() - t0)
    if not MASTER.exists():
        # a fresh checkout: build it the way scripts/run-mission does
        subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "adcs_master"], cwd=ROOT, check=True)
    master = run_master(STOP, OUT / f"master_{int(STOP)}",
                        extra=["--fmu-dir", str(ROOT / "target" / "fmu"), "--seed", str(default_seed())])
    return r, master


IDEAL_TRACKER_STOP_S = 1000.0  # the tumble of the first 1000 s: |w| >= 0.02 rad/s throughout


@pytest.fixture(scope="module")
def ideal_tracker_runs():
    """The default SSD with the sensors' st_ideal = true (a ParameterBinding added; the real head
    has no stars above 2 deg/s, so the tumble's estimate needs the seed's tracker), the first
    IDEAL_TRACKER_STOP_S s in libcosim and in the fmpy Gauss-Seidel loop (the master's coupling):
    {name: (t, records)}."""
    OUT.mkdir(parents=True, exist_ok=True)
    text = SSD.read_text()
    head, sep, tail = text.partition('<ssd:Component name="sensors"')
    connectors_end = "</ssd:Connectors>\n"
    i = tail.index(connectors_end) + len(connectors_end)
    binding = (
        '        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n'
        '              <ssv:ParameterSet version="1.0" name="ideal_tracker">\n                <ssv:Parameters>\n'
        '                  <ssv:Parameter name="st_ideal"><ssv:Boolean value="true"/></ssv:Parameter>\n'
        '                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n'
        '          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n'
    )
    # OUT is ROOT/out/interop: the SSD's sources ../../target/fmu/ resolve there as from master/systems
    path = OUT / "adcs_ideal_tracker.ssd"
    path.write_text(head + sep + tail[:i] + binding + tail[i:])
    t, rec = loop_libcosim(path, IDEAL_TRACKER_STOP_S)
    out = {"libcosim": (t, rec)}
    out["fmpy Gauss-Seidel"] = loop_fmpy(Ssd(path), IDEAL_TRACKER_STOP_S, "gauss-seidel")
    return out


@pytest.fixture(scope="module")
def figs(runs):
    r, (wall, metrics, _) = runs
    settling = float(scenario_metrics().get("settling_time_s", 3000.0))
    out = {name: figures(t, rec, settling_time_s=settling) for name, (t, rec, _) in r.items()}
    master = {k: metrics.get(k) for k in ("detumble_time_s", "handover_time_s", "ape_p9973_deg", "ad_error_p9973_deg")}
    text = figures_table(f"Mission figures, {STOP:g} s (settling {settling:g} s after the handover)", out, master)
    if master["handover_time_s"] is None and master["detumble_time_s"] is not None:
        win = (master["detumble_time_s"], np.inf)
        wf = {name: figures(t, rec, window=win) for name, (t, rec, _) in r.items()}
        text += "\n" + figures_table(f"APE and AD error from the master's detumbling time ({win[0]:g} s) to the end "
                                      "(no handover within the run; the master = fmpy Gauss-Seidel)",
                                      {k: v for k, v in wf.items() if k != "fmpy Gauss-Seidel"}, wf["fmpy Gauss-Seidel"])
    text += "\nWall time: " + ", ".join(f"{n} {w:.1f} s" for n, (_, _, w) in r.items()) + f", master {wall:.1f} s\n"
    (OUT / f"figures_{int(STOP)}.md").write_text(text)
    print("\n" + text)
    return out, master


def test_libcosim_runs_the_default_ssd_unchanged(runs):
    """from_ssp_file on master/systems/adcs_default.ssd itself (its sources
    ../../target/fmu/<unit>.fmu resolve relative to the SSD, so nothing is staged) reaches the
    stop time with every recorded value finite, the tip-off rate 0.08 rad/s per axis at t = 0."""
    r, _ = runs
    t, rec, _ = r["libcosim"]
    assert abs(t[-1] - STOP) < 1e-9 and len(t) == int(round(STOP / H)) + 1
    assert all(np.all(np.isfinite(v)) for v in rec.values())
    np.testing.assert_array_equal(vec_series(rec, "plant.omega_BN_B")[0], [0.08, 0.08, 0.08])
    assert set(np.unique(rec["gnc.mode"])) <= {1.0, 2.0}


def test_libcosim_takes_the_step_size_from_the_ssd():
    """The SSD's DefaultExperiment carries libcosim's annotation osp:FixedStepAlgorithm
    baseStepSize="0.1", so from_ssp_file(ssd) with no step size builds the execution (without it
    libcosim 0.11.2 crashed with a segmentation fault, tests/INTEROP.md): in a child process, so
    that a crash fails this test only: one step takes it to t = 0.1 s, and it runs on to 1 s."""
    code = f"""
import sys
sys.path.insert(0, {str(ROOT / "tests")!r})
from interop_helpers import _cosim
Execution = _cosim()[0]
ex = Execution.from_ssp_file({str(SSD)!r})
assert ex.step(1), "step failed"
first = ex.status().current_time
assert ex.simulate_until(1_000_000_000), "simulate_until failed"
print(first, ex.status().current_time)
"""
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, (p.returncode, p.stderr[-2000:])
    assert p.stdout.split() == ["100000000", "1000000000"], p.stdout


def test_the_ssd_parameter_bindings_reach_the_units(tmp_path):
    """The SSD's values equal the FMUs' defaults, so a copy changes one (omega0_BN_B[1] = 0.05,
    sources made absolute): libcosim and the SSD-driven fmpy loop both start the plant at
    0.05 rad/s, i.e. both apply the components' inline ParameterBindings."""
    text = SSD.read_text()
    old = '<ssv:Parameter name="omega0_BN_B[1]"><ssv:Real value="0.08"/>'
    assert old in text
    text = text.replace(old, '<ssv:Parameter name="omega0_BN_B[1]"><ssv:Real value="0.05"/>')
    text = text.replace('source="../../target/fmu/', f'source="{ROOT / "target" / "fmu"}/')
    ssd = tmp_path / "changed.ssd"
    ssd.write_text(text)
    t, rec = loop_libcosim(ssd, 1.0)
    assert rec["plant.omega_BN_B[1]"][0] == 0.05 and rec["plant.omega_BN_B[2]"][0] == 0.08
    t, rec = loop_fmpy(Ssd(ssd), 1.0, "gauss-seidel")
    assert rec["plant.omega_BN_B[1]"][0] == 0.05 and rec["plant.omega_BN_B[2]"][0] == 0.08


def test_libcosim_is_the_jacobi_loop_bit_for_bit(runs):
    """libcosim's fixed-step algorithm is Jacobi with one step of delay on every connection;
    the fmpy Jacobi loop on libcosim's grid gives the same records, bit for bit, at all points."""
    r, _ = runs
    tl, rl, _ = r["libcosim"]
    tj, rj, _ = r["fmpy Jacobi"]
    np.testing.assert_array_equal(tl, tj)
    for name in rj:
        np.testing.assert_array_equal(rl[name], rj[name], err_msg=name)


def test_fmpy_loop_from_the_ssd_is_our_master_bit_for_bit(runs, figs):
    """The fmpy Gauss-Seidel loop (plant -> sensors -> GNC, t = k 1e8 ns / 1e9, h = 0.1) equals
    our master's results.csv in every recorded column at every record (1 s), bit for bit, and
    its figures equal the master's metrics.json (to 1e-9: the percentile is computed twice)."""
    r, (_, metrics, (tm, cols)) = runs
    t, rec, _ = r["fmpy Gauss-Seidel"]
    idx = np.searchsorted(t, tm)
    np.testing.assert_array_equal(t[idx], tm)
    common = [n for n in rec if n in cols]
    assert len(common) >= 20, common
    for name in common:
        np.testing.assert_array_equal(rec[name][idx], cols[name], err_msg=name)
    f, master = figs
    rows = compare_figures(f["fmpy Gauss-Seidel"], master, rec, t, delay_steps=0)
    assert all(ok for *_, ok in rows), rows


def test_libcosim_mission_figures_agree_with_our_master(runs, figs):
    """Detumbling and handover times within 2 %, APE (99.73 %) within 0.1 deg + 5 %, AD error
    (99.73 %) within the bound its two extra steps of coupling delay allow
    (interop_helpers.compare_figures); a figure present in one run must be in the other. Over
    1 orbit there is no handover, so the pointing figures are absent in both; the same
    comparison is then made over the detumbled part of the run (from the master's detumbling
    time to the end), where APE and AD error exist."""
    r, (_, metrics, _) = runs
    f, master = figs
    t, rec, _ = r["libcosim"]
    rows = compare_figures(f["libcosim"], master, rec, t, delay_steps=2)
    assert all(ok for *_, ok in rows), rows
    if master["handover_time_s"] is None and master["detumble_time_s"] is not None:
        win = (master["detumble_time_s"], np.inf)
        tg, rg, _ = r["fmpy Gauss-Seidel"]  # bit for bit the master (test above)
        ref = figures(tg, rg, window=win)
        got = figures(t, rec, window=win)
        assert ref["ape_p9973_deg"] is not None and got["ape_p9973_deg"] is not None
        rows = compare_figures(got, ref, rec, t, delay_steps=2)
        assert all(ok for *_, ok in rows), rows


def test_libcosim_determination_error_is_the_coupling_delay(ideal_tracker_runs):
    """In libcosim the GNC's estimate at t comes from measurements of the truth at t - 2h
    (plant -> sensors and sensors -> GNC each one step late), so its AD error is
    deg(2 h |w(t)|) while the body turns fast: during detumbling (|w| >= 0.02 rad/s, after the
    first 100 s) the ratio AD / deg(2 h |w|) has median 1 +- 0.02, and against the truth of
    two steps earlier the estimate is as good as in our master (99.73 % below 0.05 deg), whose
    own AD error there is below 0.02 deg (0.014 deg: while tumbling the MEKF allows for an
    inertia known to 5 %, mekf_inertia_sigma, which costs accuracy when it is exact; 0.004 deg
    without that allowance). With the seed's ideal tracker (st_ideal, ideal_tracker_runs): the
    real head gives no stars while the body turns faster than 2 deg/s (issue 17)."""
    r = ideal_tracker_runs
    t, rec = r["libcosim"]
    a = mat_series(rec, "plant.A_BN")
    e = mat_series(rec, "gnc.A_BN_est")
    w = np.linalg.norm(vec_series(rec, "plant.omega_BN_B"), axis=1)
    sel = (t > 100.0) & (w >= 0.02) & (rec["gnc.mode"] == 1)
    assert sel.sum() > 1000
    ratio = angle_series(e, a)[sel] / np.degrees(2 * H * w[sel])
    assert abs(np.median(ratio) - 1.0) < 0.02, np.median(ratio)
    lagged = angle_series(e[2:], a[:-2])[sel[2:]]
    assert np.percentile(lagged, 99.73) < 0.05, np.percentile(lagged, 99.73)
    tg, rg = r["fmpy Gauss-Seidel"]
    ad_master = angle_series(mat_series(rg, "gnc.A_BN_est"), mat_series(rg, "plant.A_BN"))[sel]
    assert np.percentile(ad_master, 99.73) < 0.02, np.percentile(ad_master, 99.73)


def test_fmpy_simulate_ssp_falls_short_where_documented(tmp_path):
    """fmpy 0.3.32's simulate_ssp cannot run the system (tests/INTEROP.md lists why): it opens
    only .ssp archives (a .ssd file is not a zip), and in an archive staged with the same SSD
    (only its sources pointing into the archive) it starts every connector at 0.0, so the
    sensors get A_BN = 0 at the first step and refuse it. If fmpy improves, this test fails:
    then update tests/INTEROP.md."""
    import zipfile

    from fmpy.fmi1 import FMICallException
    from fmpy.ssp.simulation import simulate_ssp

    repoint_fmpy_log_proxy()  # simulate_ssp logs through fmpy's proxy (interop_helpers)
    with pytest.raises(zipfile.BadZipFile):
        simulate_ssp(str(SSD), stop_time=1.0, step_size=H)
    ssp = tmp_path / "adcs_default.ssp"
    text = SSD.read_text().replace("../../target/fmu/", "resources/")
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", text)
        for u in ("adcs_plant", "adcs_sensors", "adcs_gnc"):
            z.write(ROOT / "target" / "fmu" / f"{u}.fmu", f"resources/{u}.fmu")
    with pytest.raises(FMICallException, match="fmi2DoStep"):
        simulate_ssp(str(ssp), stop_time=1.0, step_size=H)


def test_the_loops_fit_the_ci_budget(runs):
    """1 orbit in every tool stays well inside the CI budget (each loop below 120 s here; about
    4 s for libcosim, 2-3 s per fmpy loop, 1 s for the master on 2 cores)."""
    r, (wall, _, _) = runs
    if STOP > ORBIT_S:
        pytest.skip("the CI budget is for 1 orbit")
    for name, (_, _, w) in r.items():
        assert w < 120.0, (name, w)
    assert wall < 120.0
