//! Inverse dynamics of the public walking trial against OpenSim's own
//! result (the data live outside the repository: see `common::data_dir`;
//! missing, they skip these tests, except under CI, where they fail them).

use humdyn::inverse::Filter;
use humdyn::inverse::trial::{Ground, Plates, osim_trial};
use humdyn::io::{loads, osim, sto};
mod common;

use common::data_dir;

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
    let (sol, notes) =
        osim_trial(&model, &motion, Some(&plates), Filter::OpenSim { cutoff: 6.0 }, vec![], None).expect("ID");
    assert!(notes.is_empty(), "every column is a coordinate and every coordinate is given: {notes:?}");
    assert_eq!(sol.generalized.rows.len(), reference.rows.len(), "frames");
    let mut worst = 0.0f64;
    for label in &reference.labels[1..] {
        let ours = sol.generalized.column(label).unwrap_or_else(|| panic!("no column {label}"));
        let theirs = reference.column(label).unwrap();
        let err = ours.iter().zip(&theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let k = ours
            .iter()
            .zip(&theirs)
            .enumerate()
            .max_by(|a, b| (a.1.0 - a.1.1).abs().total_cmp(&(b.1.0 - b.1.1).abs()))
            .unwrap()
            .0;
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
    let a = common::agreement(ours, theirs);
    (a.r, a.rms_percent_of_range)
}

const LEG_MOMENTS: [&str; 6] = [
    "hip_flexion_r_moment",
    "knee_angle_r_moment",
    "ankle_angle_r_moment",
    "hip_flexion_l_moment",
    "knee_angle_l_moment",
    "ankle_angle_l_moment",
];

fn human_against_opensim(
    o: &humdyn::human::HumanOptions,
    hip: nalgebra::Vector3<f64>,
    offsets: &[(String, f64)],
    min_r: f64,
    max_rms: f64,
) {
    let Some(d) = data_dir() else { return };
    let model = humdyn::human::human(o).expect("human");
    let motion = sto::parse_file(&d.join("subject01_walk_IK.mot")).expect("mot");
    let grf = sto::parse_file(&d.join("subject01_walk_grf.mot")).expect("grf");
    let ext = loads::parse_file(&d.join("subject01_walk_grf.xml")).expect("xml");
    let reference = sto::parse_file(&d.join("subject01_walk_ID.sto")).expect("ID");
    let plates = Plates { table: &grf, loads: &ext, lowpass: None };
    let (sol, ignored) = humdyn::inverse::trial::human_trial(
        &model,
        &humdyn::inverse::trial::HumanFit { hip_offset: hip, angle_offsets: offsets.to_vec() },
        &motion,
        humdyn::inverse::trial::Ground::Plates(&plates),
        Filter::OpenSim { cutoff: 6.0 },
        vec![],
        None,
    )
    .expect("ID");
    println!("ignored columns {ignored:?}");
    for label in LEG_MOMENTS {
        let (r, rms) = agreement(&sol.generalized.column(label).unwrap(), &reference.column(label).unwrap());
        println!("{label:24} r = {r:.4}, RMS = {rms:.2} % of OpenSim's range");
        let (a, b) = (sol.generalized.column(label).unwrap(), reference.column(label).unwrap());
        let d: Vec<String> = a.iter().zip(&b).step_by(5).map(|(x, y)| format!("{:.0}", x - y)).collect();
        println!("  diff every 5 frames: {}", d.join(" "));
        assert!(r >= min_r && rms <= max_rms, "{label}: r {r}, rms {rms} %");
    }
}

#[test]
fn human_scaled_by_height_and_mass_follows_opensim() {
    let mut o = humdyn::human::HumanOptions::new(1.80, 72.6, humdyn::human::Sex::Male);
    o.three_dof = humdyn::human::ThreeDof::Euler;
    o.rigid_spine = true;
    let h = humdyn::inverse::trial::GENERIC_HIP_OFFSET;
    human_against_opensim(
        &o,
        nalgebra::Vector3::new(h[0], h[1], 0.0),
        &humdyn::inverse::trial::generic_offsets(),
        0.98,
        8.0,
    );
}

#[test]
fn ground_reactions_estimated_from_the_motion_follow_the_plates() {
    let Some(d) = data_dir() else { return };
    let mut o = humdyn::human::HumanOptions::new(1.80, 72.6, humdyn::human::Sex::Male);
    o.three_dof = humdyn::human::ThreeDof::Euler;
    o.rigid_spine = true;
    let model = humdyn::human::human(&o).expect("human");
    let motion = sto::parse_file(&d.join("subject01_walk_IK.mot")).expect("mot");
    let grf = sto::parse_file(&d.join("subject01_walk_grf.mot")).expect("grf");
    let ext = loads::parse_file(&d.join("subject01_walk_grf.xml")).expect("xml");
    let h = humdyn::inverse::trial::GENERIC_HIP_OFFSET;
    let fit =
        humdyn::inverse::trial::HumanFit { hip_offset: nalgebra::Vector3::new(h[0], h[1], 0.0), angle_offsets: vec![] };
    let filter = Filter::OpenSim { cutoff: 6.0 };
    let plates = Plates { table: &grf, loads: &ext, lowpass: None };
    let (measured, _) =
        humdyn::inverse::trial::human_trial(&model, &fit, &motion, Ground::Plates(&plates), filter, vec![], None)
            .expect("measured");
    let (estimated, _) =
        humdyn::inverse::trial::human_trial(&model, &fit, &motion, Ground::Estimated(None), filter, vec![], None)
            .expect("estimated");
    // the residual's figures recomputed over all the frames from the root's
    // reaction columns are the solver's own
    let all = estimated.crop(0..estimated.reactions.rows.len());
    for (a, b) in [
        (all.residuals.force_rms, estimated.residuals.force_rms),
        (all.residuals.force_peak, estimated.residuals.force_peak),
        (all.residuals.moment_rms, estimated.residuals.moment_rms),
        (all.residuals.moment_peak, estimated.residuals.moment_peak),
    ] {
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "cropped residual {a} against the solver's {b}");
    }
    // vertical forces (world z) of each foot
    for side in ["right", "left"] {
        let m = measured.kinetics.column(&format!("{side}_force_z")).unwrap();
        let e = estimated.kinetics.column(&format!("{side}_force_z")).unwrap();
        let (r, rms) = agreement(&e, &m);
        let bw = 72.6 * 9.81;
        let rms_bw = 100.0 * (e.iter().zip(&m).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / e.len() as f64).sqrt() / bw;
        println!("{side} vertical GRF estimated vs plates: r = {r:.3}, RMS = {rms:.1} % of range = {rms_bw:.1} % BW");
        assert!(r > 0.9 && rms_bw < 15.0, "{side}: r {r}, {rms_bw} % BW");
    }
    let reference = sto::parse_file(&d.join("subject01_walk_ID.sto")).expect("ID");
    for label in LEG_MOMENTS {
        let (r, rms) = agreement(&estimated.generalized.column(label).unwrap(), &reference.column(label).unwrap());
        println!("{label:24} with estimated GRF: r = {r:.3}, RMS = {rms:.1} % of OpenSim's range");
        // the estimate's own accuracy: the shape of the moments survives
        assert!(r > 0.8, "{label}: r {r} with estimated GRF");
    }
    println!(
        "root residual with estimated GRF: force RMS {:.1} N, moment RMS {:.1} N·m",
        estimated.residuals.force_rms, estimated.residuals.moment_rms
    );
}

#[test]
fn human_scaled_to_the_subjects_segment_lengths_follows_opensim() {
    let Some(d) = data_dir() else { return };
    let subject = osim::parse_file(&d.join("subject01.osim")).expect("osim");
    let mut o = humdyn::human::HumanOptions::new(1.80, 72.6, humdyn::human::Sex::Male);
    o.three_dof = humdyn::human::ThreeDof::Euler;
    o.rigid_spine = true;
    let (lengths, notes) = humdyn::human::scaling::lengths_from_osim(&subject.model).expect("lengths");
    for n in &notes {
        println!("scaling: {n}");
    }
    o.lengths = lengths;
    let hip = humdyn::inverse::trial::osim_hip_offset(&subject).expect("hip centres");
    println!("mid-hip in the subject's pelvis frame: {hip:?}");
    let offsets = humdyn::inverse::human::sagittal_offsets(&humdyn::inverse::trial::osim_knees(&subject));
    println!("sagittal offsets {offsets:?}");
    assert!(
        (offsets[0].1 - humdyn::inverse::trial::GENERIC_KNEE_ANGLE).abs() < 1e-6,
        "the generic angle is gait2392's"
    );
    human_against_opensim(&o, hip, &offsets, 0.99, 4.0);
}

#[test]
fn human_configurations_survive_the_motion_table_and_the_joint_map() {
    use humdyn::inverse::CoordinateMap;
    use humdyn::inverse::human::{HumanMap, human_motion_table};
    let mut o = humdyn::human::HumanOptions::new(1.70, 65.0, humdyn::human::Sex::Female);
    o.three_dof = humdyn::human::ThreeDof::Euler;
    o.rigid_spine = true;
    let model = humdyn::human::human(&o).expect("human");
    let mut r = common::rng(5);
    let (times, qs): (Vec<f64>, Vec<Vec<f64>>) = (0..40)
        .map(|k| {
            // random configurations near the standing pose, the root turning
            // through more than a full turn about the vertical
            let mut q = model.random_configuration(&mut r).as_slice().to_vec();
            let yaw = 0.2 * k as f64;
            let rot = nalgebra::UnitQuaternion::from_euler_angles(0.1, -0.2, yaw)
                * nalgebra::UnitQuaternion::from_matrix(&humdyn::spatial::rotation::quat_matrix(
                    &model.pose("standing").unwrap()[3..7],
                ));
            q[3..7].copy_from_slice(&[rot.w, rot.i, rot.j, rot.k]);
            (k as f64 * 0.01, q)
        })
        .unzip();
    let table = human_motion_table(&model, &times, &qs).expect("table");
    let names: Vec<String> = table.labels[1..].to_vec();
    let map = HumanMap::new(&model, &names, nalgebra::Vector3::zeros(), &[]).expect("map");
    assert!(map.ignored.is_empty(), "{:?}", map.ignored);
    let (mut q, mut v, mut a) = (vec![0.0; model.nq()], vec![0.0; model.nv()], vec![0.0; model.nv()]);
    let zero = vec![0.0; names.len()];
    let mut worst = 0.0f64;
    for (row, q_ref) in table.rows.iter().zip(&qs) {
        map.map(&row[1..], &zero, &zero, &mut q, &mut v, &mut a);
        let sign = if q[3] * q_ref[3] + q[4] * q_ref[4] + q[5] * q_ref[5] + q[6] * q_ref[6] < 0.0 { -1.0 } else { 1.0 };
        for k in 0..model.nq() {
            let s = if (3..7).contains(&k) { sign } else { 1.0 };
            worst = worst.max((q[k] - s * q_ref[k]).abs());
        }
    }
    println!("configurations through the table and back: {worst:.1e}");
    assert!(worst < 1e-12);
}

#[test]
fn a_bvh_walk_written_from_the_human_model_gives_back_its_motion_and_its_dynamics() {
    use humdyn::io::bvh::{BvhUnits, parse_str, write_bvh};
    use humdyn::motion::retarget::{RetargetOptions, retarget};
    use humdyn::motion::{GaitParameters, GaitPattern};
    let mut o = humdyn::human::HumanOptions::new(1.75, 70.0, humdyn::human::Sex::Male);
    o.three_dof = humdyn::human::ThreeDof::Euler;
    o.rigid_spine = true;
    let model = humdyn::human::human(&o).expect("human");
    // one stride of the gait pattern at 1.2 m/s, 100 Hz: hips, knees and
    // ankles from the pattern, the root moving forward at the speed
    let gait = GaitPattern::new(&GaitParameters::from_speed_cadence(1.2, 110.0)).expect("gait");
    let standing = model.pose("standing").unwrap().to_vec();
    let idx = |j: &str| model.idx_q(model.joint_index(j).unwrap());
    let (mut g, mut gd, mut gdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let times: Vec<f64> = (0..=(gait.stride_time() * 100.0) as usize).map(|k| k as f64 * 0.01).collect();
    let qs: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            gait.eval(t, &mut g, &mut gd, &mut gdd).expect("gait");
            let mut q = standing.clone();
            q[0] += gait.pelvis_tx(t);
            // hip_flexion_r, knee_flexion_r, ankle_dorsiflexion_r, then left
            for (k, s) in ["r", "l"].iter().enumerate() {
                q[idx(&format!("hip_{s}"))] = -g[3 * k];
                q[idx(&format!("knee_{s}"))] = g[3 * k + 1];
                q[idx(&format!("ankle_{s}"))] = -g[3 * k + 2];
            }
            q
        })
        .collect();
    let (mut bvh, of_body) = common::skeleton::standing_skeleton(&model);
    let clavicle = vec![nalgebra::Matrix3::identity(); qs.len()];
    bvh.motion.frames = common::skeleton::frames_for(&model, &bvh.motion, &of_body, &qs, &clavicle);
    let text = write_bvh(&bvh);
    if let Ok(p) = std::env::var("HUMDYN_WRITE_BVH") {
        std::fs::write(p, &text).unwrap();
    }
    let back = parse_str(&text, "walk.bvh", BvhUnits::Auto).expect("reads");
    let r = retarget(&back.motion, &model, &RetargetOptions::default()).expect("retargets");
    let mut worst = 0.0f64;
    for (a, b) in r.q.iter().zip(&qs) {
        for k in 7..model.nq() {
            worst = worst.max((a[k] - b[k]).abs());
        }
        for k in 0..3 {
            worst = worst.max((a[k] - b[k]).abs());
        }
    }
    println!("BVH walk → retargeted configurations: largest difference {worst:.1e}");
    assert!(worst < 1e-7, "{worst}");
    // inverse dynamics of it equals that of the configurations it was
    // written from (ground reactions estimated alike)
    let fit = humdyn::inverse::trial::HumanFit { hip_offset: nalgebra::Vector3::zeros(), angle_offsets: vec![] };
    let solve = |q: &[Vec<f64>]| {
        let table = humdyn::inverse::human::human_motion_table(&model, &r.times, q).expect("table");
        let filter = Filter::Butterworth { cutoff: 6.0, order: 2 };
        humdyn::inverse::trial::human_trial(&model, &fit, &table, Ground::Estimated(None), filter, vec![], None)
            .expect("inverse dynamics")
    };
    let (sol, ignored) = solve(&r.q);
    let (direct, _) = solve(&qs);
    assert!(ignored.is_empty(), "{ignored:?}");
    let mut worst = 0.0f64;
    for (a, b) in sol.generalized.rows.iter().zip(&direct.generalized.rows) {
        for (x, y) in a.iter().zip(b) {
            assert!(x.is_finite());
            worst = worst.max((x - y).abs());
        }
    }
    println!("generalized forces, BVH path vs the configurations themselves: {worst:.1e} (N·m, N)");
    assert!(worst < 1e-6, "{worst}");
    assert!(sol.generalized.labels.iter().any(|l| l == "knee_r_moment"));
}
