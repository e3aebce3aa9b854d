//! Every input the master refuses before a run, through the CLI, each with the phrase its
//! message must contain. The system checks run before any FMU code is loaded, so these use
//! stand-in FMUs made from the committed model descriptions (no build of the units needed).

mod common;
use common::*;
use std::path::Path;

/// Runs `adcs check` (and `adcs run`, which must refuse the same way) and expects a refusal.
fn refused(args: &[&str], phrase: &str) {
    for cmd in ["check", "run"] {
        let mut a = vec![cmd];
        a.extend_from_slice(args);
        let out_dir;
        if cmd == "run" {
            out_dir = tempfile::tempdir().unwrap();
            a.push("--out");
            a.push(out_dir.path().to_str().unwrap());
        }
        let o = run(&a);
        let (out, err) = text(&o);
        assert_eq!(o.status.code(), Some(1), "adcs {a:?} should be refused ({phrase}); stdout:\n{out}\nstderr:\n{err}");
        assert!(err.contains("adcs: refused: "), "{err}");
        assert!(err.contains(phrase), "adcs {a:?}: expected {phrase:?} in:\n{err}");
    }
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn the_default_system_checks_against_the_model_descriptions() {
    let d = stand_ins();
    let o = run(&["check", "--fmu-dir", d.path().to_str().unwrap()]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("66 connections") && out.contains("mission figures: on"), "{out}");
}

/// `adcs check my_system.ssd`, a bare file name in the current folder, resolves its sources
/// against the current folder (issue #15: it was refused with "cannot resolve : cannot make an
/// empty path absolute", while `./my_system.ssd` worked).
#[test]
fn a_bare_ssd_file_name_in_the_current_folder() {
    let d = stand_ins();
    let ssd = default_ssd().replace("../../target/fmu/", "");
    write(d.path(), "my_system.ssd", &ssd);
    let o = adcs().current_dir(d.path()).args(["check", "my_system.ssd"]).output().unwrap();
    let (out, err) = text(&o);
    assert!(o.status.success(), "{out}\n{err}");
    assert!(out.contains("66 connections") && out.contains("system "), "{out}");
}

#[test]
fn missing_fmu() {
    let d = tempfile::tempdir().unwrap();
    refused(&["--fmu-dir", d.path().to_str().unwrap()], "no such file (missing FMU) (component `plant`)");
}

#[test]
fn invalid_fmus() {
    let d = stand_ins();
    let dir = d.path().to_str().unwrap();
    std::fs::write(d.path().join("adcs_plant.fmu"), "not a zip").unwrap();
    refused(&["--fmu-dir", dir], "not an FMU: not a zip archive");
    zip(&d.path().join("adcs_plant.fmu"), &[("readme.txt", b"x")]);
    refused(&["--fmu-dir", dir], "no modelDescription.xml");
    zip(&d.path().join("adcs_plant.fmu"), &[("modelDescription.xml", b"<fmiModelDescription fmiVersion=\"2.0\">")]);
    refused(&["--fmu-dir", dir], "is not a valid FMI 2.0 model description");
    let md = std::fs::read_to_string(repo_root().join("modelDescriptions/adcs_plant.xml")).unwrap();
    zip(&d.path().join("adcs_plant.fmu"), &[("modelDescription.xml", md.as_bytes())]);
    refused(&["--fmu-dir", dir], "has no binary for this platform: binaries/linux64/adcs_plant.so");
    let md3 = md.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1);
    zip(
        &d.path().join("adcs_plant.fmu"),
        &[("modelDescription.xml", md3.as_bytes()), ("binaries/linux64/adcs_plant.so", b"x")],
    );
    refused(&["--fmu-dir", dir], "fmiVersion = \"3.0\"");
}

#[test]
fn unknown_variable_in_a_connection() {
    let d = stand_ins();
    let ssd = default_ssd().replace("\"b_B[2]\"", "\"b_X[2]\"");
    let f = write(d.path(), "sys.ssd", &ssd);
    refused(
        &[&f, "--fmu-dir", d.path().to_str().unwrap()],
        "connector `b_X[2]` is not a variable of adcs_plant.fmu (unknown variable)",
    );
}

#[test]
fn type_mismatch() {
    let d = stand_ins();
    let dir = d.path().to_str().unwrap();
    // the SSD declares a type the FMU's variable does not have
    let ssd = default_ssd()
        .replacen(
            r#"<ssd:Connector name="st_n" kind="output"><ssc:Integer/>"#,
            r#"<ssd:Connector name="st_n" kind="output"><ssc:Real/>"#,
            1,
        )
        .replacen(
            r#"<ssd:Connector name="st_n" kind="input"><ssc:Integer/>"#,
            r#"<ssd:Connector name="st_n" kind="input"><ssc:Real/>"#,
            1,
        );
    let f = write(d.path(), "a.ssd", &ssd);
    refused(
        &[&f, "--fmu-dir", dir],
        "connector `st_n` is declared Real in the SSD but the FMU's variable is Integer (type mismatch)",
    );
    // a connection between a Real and an Integer, types left to the FMUs
    let ssd = default_ssd()
        .replacen(
            r#"<ssd:Connector name="mag_seq" kind="output"><ssc:Integer/></ssd:Connector>"#,
            r#"<ssd:Connector name="mag_seq" kind="output"/><ssd:Connector name="mag_b[1]" kind="output"/>"#,
            1,
        )
        .replacen(r#"<ssd:Connector name="mag_b[1]" kind="output"><ssc:Real/></ssd:Connector>"#, "", 1)
        .replacen(
            r#"<ssd:Connector name="mag_seq" kind="input"><ssc:Integer/></ssd:Connector>"#,
            r#"<ssd:Connector name="mag_seq" kind="input"/>"#,
            1,
        )
        .replacen(
            r#"startConnector="mag_b[1]" endElement="gnc" endConnector="mag_b[1]""#,
            r#"startConnector="mag_b[1]" endElement="gnc" endConnector="mag_seq""#,
            1,
        )
        .replacen(
            r#"startConnector="mag_seq" endElement="gnc" endConnector="mag_seq""#,
            r#"startConnector="mag_seq" endElement="gnc" endConnector="mag_b[1]""#,
            1,
        );
    let f = write(d.path(), "b.ssd", &ssd);
    refused(&[&f, "--fmu-dir", dir], "type mismatch, Real → Integer");
    // declared types that differ: caught by the SSD check itself
    let ssd = default_ssd().replacen(
        r#"<ssd:Connector name="h_rw" kind="input"><ssc:Real/>"#,
        r#"<ssd:Connector name="h_rw" kind="input"><ssc:Integer/>"#,
        1,
    );
    let f = write(d.path(), "c.ssd", &ssd);
    refused(&[&f, "--fmu-dir", dir], "type mismatch, Real → Integer");
}

#[test]
fn causality_mismatch() {
    let d = stand_ins();
    let dir = d.path().to_str().unwrap();
    // the SSD calls an FMU output an input
    let ssd = default_ssd().replacen(r#"<ssd:Connector name="h_rw" kind="output"><ssc:Real/></ssd:Connector>"#, r#"<ssd:Connector name="h_rw" kind="output"><ssc:Real/></ssd:Connector><ssd:Connector name="E_kin" kind="input"><ssc:Real/></ssd:Connector>"#, 1);
    let f = write(d.path(), "a.ssd", &ssd);
    refused(&[&f, "--fmu-dir", dir], "connector `E_kin` is declared input in the SSD but the FMU's variable has causality output (causality mismatch)");
    // a connection into a connector declared as an output
    let ssd = default_ssd().replacen(
        r#"<ssd:Connector name="m_cmd[1]" kind="input">"#,
        r#"<ssd:Connector name="m_cmd[1]" kind="output">"#,
        1,
    );
    let f = write(d.path(), "c.ssd", &ssd);
    refused(
        &[&f, "--fmu-dir", dir],
        "connection gnc.m_cmd[1] → plant.m_cmd[1]: the end connector is of kind output; expected input",
    );
    // a parameter declared as an input connector
    let ssd = default_ssd().replacen(r#"<ssd:Connector name="h_rw" kind="input"><ssc:Real/></ssd:Connector>"#, r#"<ssd:Connector name="h_rw" kind="input"><ssc:Real/></ssd:Connector><ssd:Connector name="kp[1]" kind="input"><ssc:Real/></ssd:Connector>"#, 1);
    let f = write(d.path(), "b.ssd", &ssd);
    refused(
        &[&f, "--fmu-dir", dir],
        "connector `kp[1]` is declared input in the SSD but the FMU's variable has causality parameter",
    );
}

#[test]
fn steps_and_stop_that_do_not_fit_the_tick() {
    let d = stand_ins();
    let dir = d.path().to_str().unwrap();
    let sc = write(d.path(), "a.toml", "tick_s = 0.1\n[step_s]\nplant = 0.1\nsensors = 0.1\ngnc = 0.15\n");
    refused(
        &["--scenario", &sc, "--fmu-dir", dir],
        "component `gnc`: step 0.15 s does not fit the tick: it is not a whole number of ticks of 0.1 s",
    );
    let sc = write(d.path(), "b.toml", "[step_s]\nplant = 0.1\nsensors = 0.1\ngnc = 0.1\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir, "--stop", "1700.05"], "stop time 1700.05 s does not fit the tick");
    let sc = write(d.path(), "c.toml", "[step_s]\nplant = 0.1\nsensors = 0.1\ngnc = 0.3333333333\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir], "component `gnc`: step 0.3333333333 s");
    let sc = write(d.path(), "d.toml", "[step_s]\nplant = -0.1\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir], "component `plant`: step -0.1 s; allowed: a finite number > 0");
    let sc = write(d.path(), "e.toml", "record_interval_s = 0.25\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir], "record_interval_s = 0.25 s does not fit the tick");
}

#[test]
fn ssps_that_do_not_validate() {
    let d = stand_ins();
    let dir = d.path().to_str().unwrap();
    let f = write(d.path(), "a.ssd", "<ssd:SystemStructureDescription");
    refused(&[&f, "--fmu-dir", dir], "invalid SSP");
    let f = write(
        d.path(),
        "b.ssd",
        &default_ssd().replace("http://ssp-standard.org/SSP1/SystemStructureDescription", "urn:other"),
    );
    refused(&[&f, "--fmu-dir", dir], "expected ssd:SystemStructureDescription");
    let f = write(d.path(), "c.ssd", &default_ssd().replacen(r#"endElement="sensors""#, r#"endElement="sensor""#, 1));
    refused(&[&f, "--fmu-dir", dir], "no component named `sensor`");
    let f = write(d.path(), "d.ssp", "not an archive");
    refused(&[&f, "--fmu-dir", dir], "not a zip archive");
    refused(&["/nonexistent/system.ssd"], "invalid SSP /nonexistent/system.ssd: no such file");
}

#[test]
fn bad_parameters_and_scenarios() {
    let d = stand_ins();
    let dir = d.path().to_str().unwrap();
    refused(
        &["--fmu-dir", dir, "--set", "plant.orbit_x=1"],
        "--set plant.orbit_x: component `plant` (adcs_plant.fmu) has no variable `orbit_x`",
    );
    refused(
        &["--fmu-dir", dir, "--set", "plant.field_model=0.5"],
        "`plant.field_model` is of type Integer and cannot take the value 0.5",
    );
    refused(&["--fmu-dir", dir, "--set", "rocket.orbit_e=0.1"], "no component named `rocket`");
    refused(&["--fmu-dir", dir, "--set", "orbit_e=0.1"], "names no component");
    refused(&["--fmu-dir", dir, "--set", "plant.A_BN[1,1]=1"], "`plant.A_BN[1,1]` has causality output");
    refused(
        &["--fmu-dir", dir, "--set", "plant.omega0_BN_B=true"],
        "has no variable `omega0_BN_B` (it has 3 elements omega0_BN_B[…]: give an array, or one element)",
    );
    refused(
        &["--fmu-dir", dir, "--set", "plant.omega0_BN_B=[1,2]", "--set", "plant.orbit_e=true"],
        "`plant.orbit_e` is of type Real and cannot take the value true",
    );
    let sc = write(d.path(), "a.toml", "stop_time = 10\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir], "unknown field `stop_time`");
    let sc = write(d.path(), "b.toml", "record = [\"plant.nothing\"]\n");
    refused(
        &["--scenario", &sc, "--fmu-dir", dir],
        "record: `plant.nothing`: component `plant` (adcs_plant.fmu) has no variable `nothing` (unknown variable)",
    );
    let sc = write(d.path(), "c.toml", "[step_s]\nrocket = 0.1\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir], "scenario [step_s]: no component named `rocket`");
    let sc = write(d.path(), "d.toml", "order = [\"gnc\", \"plant\"]\n");
    refused(&["--scenario", &sc, "--fmu-dir", dir], "scenario order: it must list every component once");
    let ssd = default_ssd().replace(
        r#"<ssv:Parameter name="orbit_e"><ssv:Real value="0.02"/></ssv:Parameter>"#,
        r#"<ssv:Parameter name="orbit_ee"><ssv:Real value="0.02"/></ssv:Parameter>"#,
    );
    let f = write(d.path(), "p.ssd", &ssd);
    refused(
        &[&f, "--fmu-dir", dir],
        "SSD parameter `plant.orbit_ee`: component `plant` (adcs_plant.fmu) has no variable `orbit_ee`",
    );
}
