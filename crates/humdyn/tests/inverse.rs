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

/// Pearson correlation and RMS difference as % of the reference's range.
fn agreement(ours: &[f64], theirs: &[f64]) -> (f64, f64) {
    let n = ours.len() as f64;
    let (ma, mb) = (ours.iter().sum::<f64>() / n, theirs.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb, mut se) = (0.0, 0.0, 0.0, 0.0);
    for (a, b) in ours.iter().zip(theirs) {
        sab += (a - ma) * (b - mb);
        saa += (a - ma) * (a - ma);
        sbb += (b - mb) * (b - mb);
        se += (a - b) * (a - b);
    }
    let range = theirs.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - theirs.iter().cloned().fold(f64::INFINITY, f64::min);
    (sab / (saa * sbb).sqrt(), 100.0 * (se / n).sqrt() / range)
}

const LEG_MOMENTS: [&str; 6] = [
    "hip_flexion_r_moment",
    "knee_angle_r_moment",
    "ankle_angle_r_moment",
    "hip_flexion_l_moment",
    "knee_angle_l_moment",
    "ankle_angle_l_moment",
];

fn human_against_opensim(o: &humdyn::human::HumanOptions, hip: nalgebra::Vector3<f64>, min_r: f64, max_rms: f64) {
    let Some(d) = data_dir() else { return };
    let model = humdyn::human::human(o).expect("human");
    let motion = sto::parse_file(&d.join("subject01_walk_IK.mot")).expect("mot");
    let grf = sto::parse_file(&d.join("subject01_walk_grf.mot")).expect("grf");
    let ext = loads::parse_file(&d.join("subject01_walk_grf.xml")).expect("xml");
    let reference = sto::parse_file(&d.join("subject01_walk_ID.sto")).expect("ID");
    let plates = Plates { table: &grf, loads: &ext, lowpass: None };
    let (sol, ignored) =
        humdyn::inverse::trial::human_trial(&model, hip, &motion, Some(&plates), Filter::OpenSim { cutoff: 6.0 }, vec![], None)
            .expect("ID");
    println!("ignored columns {ignored:?}");
    for label in LEG_MOMENTS {
        let (r, rms) = agreement(&sol.generalized.column(label).unwrap(), &reference.column(label).unwrap());
        println!("{label:24} r = {r:.4}, RMS = {rms:.2} % of OpenSim's range");
        assert!(r >= min_r && rms <= max_rms, "{label}: r {r}, rms {rms} %");
    }
}

#[test]
fn human_scaled_by_height_and_mass_follows_opensim() {
    let mut o = humdyn::human::HumanOptions::new(1.80, 72.6, humdyn::human::Sex::Male);
    o.three_dof = humdyn::human::ThreeDof::Euler;
    o.rigid_spine = true;
    let h = humdyn::inverse::trial::GENERIC_HIP_OFFSET;
    human_against_opensim(&o, nalgebra::Vector3::new(h[0], h[1], 0.0), 0.98, 8.0);
}
