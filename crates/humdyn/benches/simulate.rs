//! Criterion benchmarks of whole simulations: one simulated second of the
//! 17-segment human body (from standing, limbs moving at a few tenths of a
//! rad/s, springs, damping and limits on), for each formulation and
//! integrator; and Gear's method in both formulations from a random state
//! (`--random-initial 2`: limbs at 0.5–1.5 rad/s, limits on, rtol 1e-6),
//! with each run's steps, Jacobians, factorisations and limit events
//! printed first. `cargo bench -p humdyn --bench simulate`.

use criterion::{Criterion, criterion_group, criterion_main};
use humdyn::human::{HumanOptions, Sex, human};
use humdyn::sim::{Formulation, IntegratorKind, JointForces, Settings, simulate};
use rand::SeedableRng;
use std::hint::black_box;
use std::time::Duration;

fn one_second(c: &mut Criterion) {
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human");
    let q0 = model.pose("standing").expect("standing pose").to_vec();
    let v0: Vec<f64> = (0..model.nv()).map(|k| ((k * 37 % 11) as f64 - 5.0) * 0.05).collect();
    let mut group = c.benchmark_group("simulate_human_1s");
    group.sample_size(10).measurement_time(Duration::from_secs(20)).warm_up_time(Duration::from_secs(2));
    for formulation in [Formulation::Reduced, Formulation::Body] {
        for integrator in [IntegratorKind::Bdf, IntegratorKind::Rk45, IntegratorKind::SemiImplicit] {
            // the semi-implicit Euler step: stable on the light neck between
            // the spine's soft-tissue springs (2e-4 s is not)
            let settings = Settings {
                duration: 1.0,
                formulation,
                integrator,
                rtol: 1e-6,
                atol: 1e-8,
                step: 5e-5,
                ..Default::default()
            };
            group.bench_function(format!("{}/{}", formulation.name(), integrator.name()), |b| {
                b.iter(|| {
                    let out = simulate(&model, JointForces::new(&model), &settings, &q0, &v0, &mut |_| {})
                        .expect("simulates");
                    black_box(out.stats.steps)
                })
            });
        }
    }
    group.finish();
}

fn random_state_bdf(c: &mut Criterion) {
    let model = human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human");
    let (q0, v0) = model.random_initial_state(&mut rand_pcg::Pcg64::seed_from_u64(2));
    let mut group = c.benchmark_group("simulate_human_random_state_bdf_1s");
    group.sample_size(10).measurement_time(Duration::from_secs(20)).warm_up_time(Duration::from_secs(2));
    for formulation in [Formulation::Reduced, Formulation::Body] {
        let settings = Settings {
            duration: 1.0,
            formulation,
            integrator: IntegratorKind::Bdf,
            rtol: 1e-6,
            atol: 1e-8,
            ..Default::default()
        };
        let run = || simulate(&model, JointForces::new(&model), &settings, q0.as_slice(), v0.as_slice(), &mut |_| {});
        let out = run().expect("simulates");
        let s = &out.stats;
        eprintln!(
            "{}/bdf per simulated second: {} steps, {} Jacobians, {} factorisations, {} function evaluations, {} limit events, {} restarts",
            formulation.name(),
            s.steps,
            s.jacobian_evals,
            s.factorizations,
            s.function_evals,
            out.limit_events,
            s.restarts
        );
        group.bench_function(formulation.name(), |b| b.iter(|| black_box(run().expect("simulates").stats.steps)));
    }
    group.finish();
}

criterion_group!(benches, one_second, random_state_bdf);
criterion_main!(benches);
