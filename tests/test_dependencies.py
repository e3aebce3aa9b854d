"""The <InitialUnknowns> dependencies of the model descriptions (issue 15, found in OMSimulator):
what each output declares it may depend on at the end of initialisation is checked against
what the packaged FMU does, by perturbing each input during initialisation (fmpy) and seeing
which outputs change, read both with fmi2Get* in initialization mode and after
fmi2ExitInitializationMode.

- Sound: an output never changes with an input it does not declare.
- Exact: every declared (output, input) pair is seen to change in some case, except the pairs
  named in CONSERVATIVE (declared on purpose, with the reason: the table's comment).
- The three units wired by name (every output to the input of the same name, as OMSimulator was
  given them) have no loop in their initialisation graph, so an importer that orders the
  initialisation by the dependencies needs no algebraic-loop solver.
"""

import itertools

import numpy as np
import pytest

from conftest import Unit, UNITS


def rot(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    m = np.eye(3)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, s, -s, c
    return m


A1 = rot(2, 0.3) @ rot(0, 0.2)
STARS_N = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.6, 0.8, 0]], dtype=float)
R = rot(1, 0.4)
GNC_STARS = {"mag_valid": 1, "mag_seq": 1, "st_n": 4, "st_seq": 1, "st_v": STARS_N, "st_s": (A1 @ STARS_N.T).T, "h_rw": 0.1}

# the real star tracker's geometry in which it tracks at A_BN = I and A1 (boresight near +Z_N)
SENSORS_CLEAR = {"r_N": [0.0, 0.0, 7e6], "sun_N": [1.0, 0.0, 0.0], "moon_N": [0.0, 1.0, 0.0]}

POINTING_AT_T0 = {"handover_dwell": 0.0, "mekf_p0_att": 1e-5, "mekf_p0_rate": 1e-6}
# The seed's world onboard (the tilted dipole on the seed's Earth; the default is IGRF-14 on the
# IERS Earth): the magnetometer values here pass the innovation gate of one world and not the
# other's, so each world shows dependences the other hides.
SEED_ONBOARD = {"field_model": 1, "earth_orientation": 0}
# unit -> list of (parameters, nominal inputs): the cases the perturbations start from
CASES = {
    "adcs_plant": [({}, {}), ({"omega0_BN_B": [0.01, -0.02, 0.03], "h_rw0": 0.2}, {})],
    "adcs_sensors": [({"st_ideal": True}, {}), ({"st_ideal": True}, {"A_BN": A1}),
                     ({"st_ideal": True, "st_fov": 0.05}, {}),  # a narrow cone: fewer stars
                     # the real head (issue 17), tracking at t0: no acquisition time, over the north pole
                     ({"st_acquisition_time": 0.0}, SENSORS_CLEAR), ({"st_acquisition_time": 0.0}, {**SENSORS_CLEAR, "A_BN": A1})],
    "adcs_gnc": [
        ({}, GNC_STARS),
        # a filter converged at once and no dwell: POINTING (and its commands) already at t0
        (POINTING_AT_T0, GNC_STARS),
        (POINTING_AT_T0, {**GNC_STARS, "h_rw": 0.8}),
        ({**POINTING_AT_T0, "pointing_unload_h": 0.05}, GNC_STARS),  # and a momentum dump first
        ({}, {**GNC_STARS, "st_n": 0}),
        ({}, {**GNC_STARS, "mag_valid": 0}),
        ({**POINTING_AT_T0, **SEED_ONBOARD}, GNC_STARS),
    ],
}
# unit -> input -> the values it is perturbed to, one run each
PERTURBATIONS = {
    "adcs_plant": {"m_cmd": [[1.0, -2.0, 3.0]], "rw_torque_cmd": [0.01, -0.002]},
    "adcs_sensors": {"A_BN": [A1, rot(1, 1.2)], "b_B": [[3e-5, 1e-5, -2e-5]],
                     # the real head: the Earth in view, another velocity (aberration), a rate (smear,
                     # then above the limit), the Sun and the Moon on the boresight
                     "r_N": [[7e6, 0.0, 0.0]], "v_N": [[7500.0, 0.0, 0.0]], "omega_BN_B": [[1e-3, 0, 0], [0.1, 0, 0]],
                     "sun_N": [[0.0, 0.0, 1.0]], "moon_N": [[0.0, 0.0, 1.0]]},
    "adcs_gnc": {
        "mag_b": [[3e-5, 1e-5, -2e-5], [-2e-5, 1e-5, -3e-5]],  # the second one reversed: gated out
        "mag_valid": [0, 1],
        "mag_seq": [5],
        "st_n": [0, 1, 2, 3, 4],
        "st_s": [(R @ STARS_N.T).T, np.tile(STARS_N[0], (4, 1))],  # the second one: parallel stars
        "st_v": [(R @ STARS_N.T).T, np.tile(STARS_N[0], (4, 1))],
        "st_seq": [7],
        "h_rw": [0.5, -0.3],
        "r_N": [[0.0, 7e6, 0.0], [1e3, 0.0, 0.0]],
    },
}
# (output, input) pairs declared on purpose that no case here shows (the reasons are those of
# the table's comment, fmus/adcs_gnc/model/src/lib.rs): the magnetometer reaches the mode only
# through the covariance its convergence test reads; a momentum dump at t0 needs a handover with
# more momentum than pointing_unload_h.
CONSERVATIVE = {
    "adcs_plant": set(),
    "adcs_sensors": set(),
    "adcs_gnc": {("mode", "mag_b"), ("mode", "mag_valid"), ("mode", "r_N")}
    | {("momentum_dump", i) for i in ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "h_rw", "r_N"]},
}


def base(name):
    return name.split("[")[0]


def declared(unit):
    """{output: set of inputs} from the model description's <InitialUnknowns>, by variable name."""
    u = Unit(unit)
    try:
        out = {}
        for unknown in u.md.initialUnknowns:
            deps = unknown.dependencies
            assert deps is not None, f"{unknown.variable.name}: no dependencies attribute (= every known)"
            ins = {base(v.name) for v in deps if v.causality == "input"}
            others = {v.causality for v in deps if v.causality != "input"}
            assert others <= {"parameter"}, f"{unknown.variable.name} depends on {others}"
            out.setdefault(base(unknown.variable.name), set()).update(ins)
        params = {v.name for v in u.md.modelVariables if v.causality == "parameter"}
        for unknown in u.md.initialUnknowns:
            assert params <= {v.name for v in unknown.dependencies}, "every parameter is a known of each output"
        return out
    finally:
        u.free()


def outputs_after(unit, params, inputs, where):
    u = Unit(unit)
    try:
        u.slave.setupExperiment(startTime=0.0)
        for k, v in params.items():
            u.set(k, v)
        u.slave.enterInitializationMode()
        for k, v in inputs.items():
            u.set(k, v)
        names = sorted({base(v.name) for v in u.md.modelVariables if v.causality == "output"})
        if where == "exit":
            u.slave.exitInitializationMode()
        return {n: u.get(n) for n in names}
    finally:
        u.free()


def observed(unit):
    """{output: set of inputs} whose perturbation changed the output in some case."""
    seen = {}
    for (params, nominal), where in itertools.product(CASES[unit], ["init", "exit"]):
        ref = outputs_after(unit, params, nominal, where)
        for inp, values in PERTURBATIONS[unit].items():
            for value in values:
                got = outputs_after(unit, params, {**nominal, inp: value}, where)
                for out in got:
                    if not np.array_equal(got[out], ref[out]):
                        seen.setdefault(out, set()).add(inp)
    return seen


@pytest.mark.parametrize("unit", UNITS)
def test_initial_unknowns_declare_what_each_output_depends_on(unit):
    decl = declared(unit)
    seen = observed(unit)
    undeclared = {(o, i) for o, ins in seen.items() for i in ins if i not in decl.get(o, set())}
    assert not undeclared, f"{unit}: outputs that change with inputs they do not declare: {sorted(undeclared)}"
    unseen = {(o, i) for o, ins in decl.items() for i in ins if i not in seen.get(o, set())}
    assert unseen == CONSERVATIVE[unit], (
        f"{unit}: declared but not seen (beyond the conservative pairs): {sorted(unseen - CONSERVATIVE[unit])}; "
        f"conservative pairs now seen: {sorted(CONSERVATIVE[unit] - unseen)}"
    )


def test_the_three_units_wired_by_name_have_no_initialisation_loop():
    """plant -> sensors -> GNC -> plant: each output feeds the input of the same name of the other
    units; the graph of (unit, variable) with an edge from each declared dependency has no cycle."""
    edges = {}
    inputs_of = {}
    for unit in UNITS:
        decl = declared(unit)
        u = Unit(unit)
        inputs_of[unit] = {base(v.name) for v in u.md.modelVariables if v.causality == "input"}
        u.free()
        for out, ins in decl.items():
            edges[(unit, out)] = {(unit, i) for i in ins}
    for unit, ins in inputs_of.items():
        for i in ins:
            edges[(unit, i)] = {(other, i) for other in UNITS if other != unit and (other, i) in edges}
    order, state = [], {}

    def visit(node, path):
        if state.get(node) == "done":
            return
        assert state.get(node) != "open", f"initialisation loop: {' -> '.join(map(str, path + [node]))}"
        state[node] = "open"
        for dep in edges.get(node, ()):
            visit(dep, path + [node])
        state[node] = "done"
        order.append(node)

    for node in list(edges):
        visit(node, [])
    wired = sum(1 for unit, ins in inputs_of.items() for i in ins if edges[(unit, i)])
    assert wired >= 10, f"only {wired} inputs are wired by name: the test would not see a loop"
