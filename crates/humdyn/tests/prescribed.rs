//! Prescribed motions of the human body: a walking cycle placed on the
//! ground with the supporting foot planted, and its dynamics.

use humdyn::human::{HumanOptions, Sex, ThreeDof, human};
use humdyn::motion::{GaitParameters, GaitPattern, plant};

/// The pelvis tilted forward by `a` (rad) from the standing pose.
fn tilt(q: &mut [f64], a: f64) {
    let r = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::y_axis(), a)
        * nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[3], q[4], q[5], q[6]));
    q[3..7].copy_from_slice(&[r.w, r.i, r.j, r.k]);
}

fn walking_model() -> humdyn::model::Model {
    let mut o = HumanOptions::new(1.75, 70.0, Sex::Male);
    o.three_dof = ThreeDof::Euler;
    o.rigid_spine = true;
    human(&o).expect("human")
}

/// Two strides of the gait pattern at 1.2 m/s and 110 steps/min, the pelvis
/// tilted 10° forward, planted at 200 frames per second with 10 % double
/// support: the frame times and the planted frames.
fn planted_gait(model: &humdyn::model::Model) -> (Vec<f64>, humdyn::motion::Planted) {
    let gait = GaitPattern::new(&GaitParameters::from_speed_cadence(1.2, 110.0)).unwrap();
    let idx = |j: &str| model.idx_q(model.joint_index(j).unwrap());
    let times: Vec<f64> = (0..=(2.0 * gait.stride_time() * 200.0) as usize).map(|k| k as f64 / 200.0).collect();
    let (mut g, mut gd, mut gdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let p = plant(
        model,
        &times,
        0.0,
        |t, q| {
            gait.eval(t, &mut g, &mut gd, &mut gdd)?;
            for (k, s) in ["r", "l"].iter().enumerate() {
                q[idx(&format!("hip_{s}"))] = -g[3 * k];
                q[idx(&format!("knee_{s}"))] = g[3 * k + 1];
                q[idx(&format!("ankle_{s}"))] = -g[3 * k + 2];
            }
            tilt(q, 10f64.to_radians());
            Ok(())
        },
        |t| Some(usize::from((t / gait.stride_time()).fract() >= 0.5)),
        0.1 * gait.stride_time(),
        true,
    )
    .unwrap();
    (times, p)
}

#[test]
fn a_planted_walk_keeps_the_supporting_foot_still_and_its_hip_vaults() {
    let model = walking_model();
    let (times, p) = planted_gait(&model);
    let h = &p.support_hip_height;
    let (lo, hi) = h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let x: Vec<f64> = p.qs.iter().map(|q| q[0]).collect();
    let speed = (x[x.len() - 1] - x[0]) / (times[times.len() - 1] - times[0]);
    let switches = p.support.windows(2).filter(|w| w[0] != w[1]).count();
    assert!((0.02..=0.06).contains(&(hi - lo)), "the supporting hip vaults by 2-6 cm: {}", hi - lo);
    assert!((speed - 1.2).abs() < 0.1, "the planted feet carry the body at the pattern's speed: {speed}");
    assert_eq!(switches, 3, "two supports per stride over two strides");
    println!(
        "support hip height {lo:.4}–{hi:.4} m (range {:.4}), walking speed {speed:.3} m/s, support switches {switches}, supporting foot lifts by up to {:.4} m",
        hi - lo,
        p.max_support_lift()
    );
}

#[test]
fn the_supporting_foot_rolls_without_slipping_and_the_placed_motion_has_no_kinks() {
    let model = walking_model();
    let dt = 1.0 / 200.0;
    let (times, p) = planted_gait(&model);
    let mut data = model.data();
    let mut site = |q: &[f64], name: &str| {
        humdyn::algorithms::forward_kinematics(&model, &mut data, q).unwrap();
        let fr = &model.frames()[model.frame_index(name).unwrap()];
        (data.placement(fr.body) * &fr.placement).trans
    };
    // the supporting foot does not slide: in single support its lowest
    // sole point, near the contact of its rocker, moves slowly (it rolls:
    // a point a distance d from the contact moves at d ω)
    let mut frames = 0;
    let mut slide = 0.0f64;
    for f in 1..times.len() {
        let foot = p.support[f];
        if !p.double_support[f] && !p.double_support[f - 1] && p.support[f - 1] == foot {
            let s = if foot == 0 { "r" } else { "l" };
            let low = ["heel", "met1", "met5", "toe"]
                .map(|n| format!("{n}_{s}"))
                .into_iter()
                .min_by(|a, b| site(&p.qs[f], a).z.total_cmp(&site(&p.qs[f], b).z))
                .unwrap();
            let d = site(&p.qs[f], &low) - site(&p.qs[f - 1], &low);
            slide = slide.max(d.x.hypot(d.y) / dt);
            frames += 1;
        }
    }
    assert!(frames > 100, "single support over {frames} frames");
    assert!(slide < 0.15, "the supporting foot's lowest point moves at {slide} m/s");
    // the supporting hip's height is smooth in single support: no kinks
    // (the planting on the lowest sole point made 2 cm spikes)
    let h = &p.support_hip_height;
    let mut accel = 0.0f64;
    for f in 1..times.len() - 1 {
        if (f - 1..=f + 1).all(|k| !p.double_support[k] && p.support[k] == p.support[f]) {
            accel = accel.max(((h[f + 1] - 2.0 * h[f] + h[f - 1]) / (dt * dt)).abs());
        }
    }
    assert!(accel < 10.0, "the supporting hip's vertical acceleration reaches {accel} m/s²");
    println!(
        "single support {frames} frames, the lowest sole point at ≤ {slide:.3} m/s, supporting hip's acceleration ≤ {accel:.2} m/s²"
    );
}
