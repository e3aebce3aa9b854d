//! Runs in one process, in parallel, each with its own FMU instances (what a Monte Carlo
//! campaign does): a run is fully determined by its plan and seed, whatever the threads.

mod common;
use adcs_master::defaults::{default_scenario, load_default};
use adcs_master::mission::{run, MissionPlan, RunOptions};
use common::*;
use cosim::system::{build, BuildOptions};

#[test]
fn parallel_runs_equal_sequential_runs() {
    let dir = require_fmus();
    let opts = BuildOptions { fmu_dir: Some(dir), stop_time_s: Some(120.0), ..Default::default() };
    let base = MissionPlan::new(build(&load_default().unwrap(), &default_scenario(), &opts).unwrap()).unwrap();
    let plans: Vec<_> = (1..=3)
        .map(|seed| {
            let mut p = base.clone();
            p.system.set_seed(seed).unwrap();
            p
        })
        .collect();
    let sequential: Vec<_> = plans.iter().map(|p| run(p, &RunOptions::default()).unwrap()).collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> = plans.iter().map(|p| s.spawn(move || run(p, &RunOptions::default()).unwrap())).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (a, b) in sequential.iter().zip(&parallel) {
        assert!(a.completed && b.completed);
        assert_eq!(a.trajectory, b.trajectory, "the same plan gives the same trajectory on any thread");
        assert_eq!(a.log, b.log, "each run keeps its own log");
    }
    assert_ne!(sequential[0].trajectory, sequential[1].trajectory, "another seed, other sensor noise");
    assert_eq!(sequential[0].trajectory.len(), 1201, "every 0.1 s from 0 to 120 s");
}
