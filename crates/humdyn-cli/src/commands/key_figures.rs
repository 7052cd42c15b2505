//! The key figures of a forward run, for `summary.json` and the scenario
//! checks: flight phases and touchdowns of the feet, the impact at each
//! touchdown, the conservation of angular momentum in flight, the
//! collisions of balls with the feet (restitution measured against the
//! contact law's), and the size of the root residual actuators.
//!
//! Flight is every interval in which all the feet's contacts (groups
//! `foot_r`, `foot_l`) are open, from the run's exact contact events.

use humdyn::Table;
use humdyn::contact::Environment;
use humdyn::sim::{Collision, ContactEvent, collisions};
use serde_json::{Map, Value, json};

/// How long after a touchdown its impact peak is looked for, s.
const IMPACT_WINDOW: f64 = 0.05;

/// The feet's contact groups.
const FEET: [&str; 2] = ["foot_r", "foot_l"];

/// The feet's contacts (groups `foot_r`, `foot_l`) of `env`.
fn foot_contacts(env: &Environment) -> Vec<usize> {
    (0..env.contacts.len()).filter(|&k| env.contacts[k].group.as_deref().is_some_and(|g| FEET.contains(&g))).collect()
}

/// The feet's contact status columns (`contact_<name>`) of a run in `env`,
/// for [`super::outcome::in_flight`].
pub fn foot_status_columns(env: Option<&Environment>) -> Vec<String> {
    env.map_or(vec![], |e| foot_contacts(e).iter().map(|&k| format!("contact_{}", e.contacts[k].name)).collect())
}

/// Flight phases `(take-off, touchdown)` from the contact events of the
/// feet (intervals with every foot contact open; one still open at the end
/// of the run ends there, `touchdown = None`); `table`'s first row gives the
/// contacts' states at the start.
fn flights(table: &Table, events: &[ContactEvent], env: &Environment, t0: f64) -> Vec<(f64, Option<f64>)> {
    let feet = foot_contacts(env);
    if feet.is_empty() {
        return vec![];
    }
    let mut closed = vec![false; env.contacts.len()];
    for &k in &feet {
        let column = table.column(&format!("contact_{}", env.contacts[k].name));
        closed[k] = column.and_then(|c| c.first().copied()).is_some_and(|s| s != 0.0);
    }
    let mut out = vec![];
    let mut airborne = if feet.iter().all(|&k| !closed[k]) { Some(t0) } else { None };
    for e in events {
        let Some(k) = feet.iter().copied().find(|&k| env.contacts[k].name == e.contact) else { continue };
        closed[k] = e.to.is_closed();
        let all_open = feet.iter().all(|&k| !closed[k]);
        match (airborne, all_open) {
            (None, true) => airborne = Some(e.t),
            (Some(t), false) => {
                out.push((t, Some(e.t)));
                airborne = None;
            }
            _ => {}
        }
    }
    if let Some(t) = airborne {
        out.push((t, None));
    }
    out
}

/// The key figures of a run: `table` its samples, `events` its contact
/// events, `env` its contacts, `weight` the body's weight (N).
pub fn key_figures(
    table: &Table,
    events: &[ContactEvent],
    env: Option<&Environment>,
    weight: f64,
) -> Map<String, Value> {
    let mut f = Map::new();
    f.insert("body_weight_n".into(), json!(weight));
    let time = table.column("time").unwrap_or_default();
    residual_figures(table, &mut f);
    let Some(env) = env else { return f };
    let t0 = time.first().copied().unwrap_or(0.0);
    let phases = flights(table, events, env, t0);
    // flights that begin with a take-off (not the start of the run)
    let airborne: Vec<(f64, Option<f64>)> = phases.iter().copied().filter(|(t, _)| *t > t0).collect();
    f.insert("flight_phases".into(), json!(airborne.len()));
    let longest = airborne.iter().filter_map(|(a, b)| b.map(|b| b - a)).fold(0.0, f64::max);
    f.insert("flight_time_max_s".into(), json!(longest));
    // touchdowns whose impact window the run covers
    let t_end = time.last().copied().unwrap_or(t0);
    let touchdowns: Vec<f64> = phases.iter().filter_map(|(_, b)| *b).filter(|&t| t + IMPACT_WINDOW <= t_end).collect();
    f.insert("touchdowns".into(), json!(touchdowns.len()));
    // the impact at each touchdown: the peak vertical reaction of the feet
    // within the window after it, in body weights
    let vertical: Vec<f64> = {
        let cols: Vec<Vec<f64>> = FEET.iter().filter_map(|g| table.column(&format!("grf_{g}_z"))).collect();
        (0..time.len()).map(|r| cols.iter().map(|c| c[r]).sum()).collect()
    };
    if !touchdowns.is_empty() && weight > 0.0 {
        let peaks: Vec<f64> = touchdowns
            .iter()
            .map(|&t| {
                (0..time.len())
                    .filter(|&r| time[r] >= t && time[r] <= t + IMPACT_WINDOW)
                    .map(|r| vertical[r])
                    .fold(0.0, f64::max)
                    / weight
            })
            .collect();
        f.insert("touchdown_peak_bw".into(), json!(peaks));
        f.insert("touchdown_peak_bw_min".into(), json!(peaks.iter().copied().fold(f64::INFINITY, f64::min)));
    }
    if weight > 0.0 && !vertical.is_empty() {
        f.insert("peak_vertical_grf_bw".into(), json!(vertical.iter().copied().fold(0.0, f64::max) / weight));
    }
    // angular momentum about the mass centre in flight: its largest change
    // from the first sample of each flight (norm, kg·m²/s)
    let l: Vec<Vec<f64>> =
        ["x", "y", "z"].iter().filter_map(|a| table.column(&format!("angular_momentum_{a}"))).collect();
    if l.len() == 3 && !airborne.is_empty() {
        let mut drift: f64 = 0.0;
        let mut samples = 0usize;
        for (a, b) in &airborne {
            let end = b.unwrap_or(f64::INFINITY);
            let rows: Vec<usize> = (0..time.len()).filter(|&r| time[r] > *a && time[r] < end).collect();
            if let Some(&first) = rows.first() {
                for &r in &rows {
                    let d = (0..3).map(|i| (l[i][r] - l[i][first]).powi(2)).sum::<f64>().sqrt();
                    drift = drift.max(d);
                }
                samples += rows.len();
            }
        }
        f.insert("flight_angular_momentum_drift".into(), json!(drift));
        f.insert("flight_samples".into(), json!(samples));
    }
    ball_figures(table, &collisions(events, env), &time, &mut f);
    f
}

/// The root residual actuators' size (RMS and largest force, N, and
/// moment, N·m), when the run had them.
fn residual_figures(table: &Table, f: &mut Map<String, Value>) {
    for (what, unit) in [("force", "n"), ("moment", "nm")] {
        let cols: Vec<Vec<f64>> =
            ["x", "y", "z"].iter().filter_map(|a| table.column(&format!("residual_{what}_{a}"))).collect();
        if cols.len() != 3 || cols[0].is_empty() {
            continue;
        }
        let norms: Vec<f64> =
            (0..cols[0].len()).map(|r| (0..3).map(|i| cols[i][r] * cols[i][r]).sum::<f64>().sqrt()).collect();
        let rms = (norms.iter().map(|x| x * x).sum::<f64>() / norms.len() as f64).sqrt();
        f.insert(format!("residual_{what}_rms_{unit}"), json!(rms));
        f.insert(format!("residual_{what}_max_{unit}"), json!(norms.iter().copied().fold(0.0, f64::max)));
    }
}

/// Per ball, its first collision with a foot: the speed of the foot's
/// contact point relative to the ball at the impact (the foot's own speed
/// there when the ball is at rest), the ball's speed after it, the
/// restitution measured and the contact law's.
fn ball_figures(table: &Table, hits: &[Collision], time: &[f64], f: &mut Map<String, Value>) {
    let mut done: Vec<String> = vec![];
    // a graze (approach slower than 1 cm/s) is not the kick
    for c in hits.iter().filter(|c| c.approach > 0.01) {
        let Some((ball, foot)) = FEET
            .iter()
            .find_map(|foot| c.contact.strip_suffix(&format!("_{foot}")).map(|b| (b.to_string(), foot.to_string())))
        else {
            continue;
        };
        if done.contains(&ball) {
            continue;
        }
        done.push(ball.clone());
        let p = |k: &str| format!("{ball}_{k}");
        f.insert(p("kicked_by"), json!(foot));
        f.insert(p("impact_time_s"), json!(c.t_in));
        f.insert(p("contact_time_s"), json!(c.t_out - c.t_in));
        f.insert(p("approach_speed"), json!(c.approach));
        f.insert(p("separation_speed"), json!(c.separation));
        f.insert(p("restitution"), json!(c.restitution));
        f.insert(p("restitution_law"), json!(c.law_restitution));
        f.insert(p("restitution_error"), json!((c.restitution - c.law_restitution).abs() / c.law_restitution));
        f.insert(p("foot_speed_at_impact"), json!(c.velocity_in.norm()));
        // the ball's speed at the first sample after it leaves the foot
        let v: Vec<Vec<f64>> = ["x", "y", "z"].iter().filter_map(|a| table.column(&p(&format!("com_v{a}")))).collect();
        if let (3, Some(r)) = (v.len(), time.iter().position(|&t| t >= c.t_out)) {
            let speed = (0..3).map(|i| v[i][r] * v[i][r]).sum::<f64>().sqrt();
            f.insert(p("speed_after"), json!(speed));
            f.insert(p("speed_ratio"), json!(speed / c.velocity_in.norm()));
        }
    }
}
