//! Inverse dynamics of the public walking trial against OpenSim's own
//! result (the data live outside the repository: see `data_dir`).

use humdyn::inverse::trial::{Plates, osim_trial};
use humdyn::inverse::Filter;
use humdyn::io::{loads, osim, sto};
use std::path::PathBuf;

/// The walking trial's folder: `$HUMDYN_DATA/opensim-gait10dof`, or
/// `../shared/data/opensim-gait10dof` beside the workspace.
fn data_dir() -> Option<PathBuf> {
    let base = std::env::var_os("HUMDYN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"));
    let d = base.join("opensim-gait10dof");
    if d.join("subject01.osim").exists() {
        Some(d)
    } else {
        eprintln!("SKIPPED: the walking trial is not at {} (set HUMDYN_DATA)", d.display());
        None
    }
}

#[test]
fn subject_model_reproduces_opensim_inverse_dynamics() {
    let Some(d) = data_dir() else { return };
    let model = osim::parse_file(&d.join("subject01.osim")).expect("osim");
    for n in &model.notes {
        println!("{n}");
    }
    println!("nq {} nv {} bodies {:?}", model.model.nq(), model.model.nv(), model.model.body_names());
    let motion = sto::parse_file(&d.join("subject01_walk_IK.mot")).expect("mot");
    let grf = sto::parse_file(&d.join("subject01_walk_grf.mot")).expect("grf");
    let ext = loads::parse_file(&d.join("subject01_walk_grf.xml")).expect("xml");
    let reference = sto::parse_file(&d.join("subject01_walk_ID.sto")).expect("ID");
    let plates = Plates { table: &grf, loads: &ext, lowpass: None };
    let sol = osim_trial(&model, &motion, Some(&plates), Filter::OpenSim { cutoff: 6.0 }, vec![], None).expect("ID");
    assert_eq!(sol.generalized.rows.len(), reference.rows.len(), "frames");
    let mut worst = 0.0f64;
    for label in &reference.labels[1..] {
        let ours = sol.generalized.column(label).unwrap_or_else(|| panic!("no column {label}"));
        let theirs = reference.column(label).unwrap();
        let err = ours.iter().zip(&theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let k = ours.iter().zip(&theirs).enumerate().max_by(|a, b| (a.1.0 - a.1.1).abs().total_cmp(&(b.1.0 - b.1.1).abs())).unwrap().0;
        println!("{label:28} max |diff| {err:.3e} at frame {k} (ours {:.4}, OpenSim {:.4})", ours[k], theirs[k]);
        worst = worst.max(err);
    }
    let dt = sol.generalized.times().iter().zip(reference.times()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("time grid max |diff| {dt:.2e}; worst column {worst:.3e}");
    assert!(dt < 1e-7);
    assert!(worst < 0.05, "worst difference {worst}");
}
