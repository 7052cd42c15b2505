//! Criterion benchmarks of every algorithm on the shipped humanoids (free
//! floating) and a random tree with every joint type, cycling through
//! seeded random states. `cargo bench -p humdyn`; compare with Pinocchio
//! with `tools/bench_compare.sh` (ratios measured in one run).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use humdyn::algorithms as alg;
use humdyn::human::{HumanOptions, Sex, human};
use humdyn::io::urdf::{UrdfOptions, parse_file};
use humdyn::model::Model;
use humdyn::model::random::{all_joint_types, random_tree};
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::hint::black_box;
use std::path::PathBuf;

struct State {
    q: DVector<f64>,
    v: DVector<f64>,
    a: DVector<f64>,
}

fn models() -> Vec<(String, Model)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut out = vec![];
    for name in ["simple_humanoid", "romeo_small"] {
        let path = root.join(format!("{name}.urdf"));
        let m = parse_file(&path, &UrdfOptions { floating: true, ..Default::default() }).expect("model").model;
        out.push((name.to_string(), m));
    }
    out.push(("human".into(), human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human")));
    let mut rng = Pcg64::seed_from_u64(3);
    let types = all_joint_types(&mut rng);
    out.push(("random_tree_30".into(), random_tree(&mut rng, 30, true, &types).expect("tree")));
    out
}

fn states(model: &Model) -> Vec<State> {
    let mut rng = Pcg64::seed_from_u64(0);
    (0..64)
        .map(|_| State {
            q: model.random_configuration(&mut rng),
            v: DVector::from_fn(model.nv(), |_, _| rng.random_range(-1.0..1.0)),
            a: DVector::from_fn(model.nv(), |_, _| rng.random_range(-1.0..1.0)),
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    for (name, model) in models() {
        let states = states(&model);
        let mut group = c.benchmark_group(&name);
        let mut data = model.data();
        macro_rules! time {
            ($label:expr, |$s:ident, $d:ident| $body:expr) => {
                let mut k = 0usize;
                group.bench_function(BenchmarkId::from_parameter($label), |b| {
                    b.iter(|| {
                        let $s = &states[k % states.len()];
                        k += 1;
                        let $d = &mut data;
                        black_box($body);
                    })
                });
            };
        }
        time!("forward_kinematics", |s, d| alg::forward_kinematics(&model, d, s.q.as_slice()).is_ok());
        time!("rnea", |s, d| alg::rnea(&model, d, s.q.as_slice(), s.v.as_slice(), s.a.as_slice()).is_ok());
        time!("nle", |s, d| alg::nle(&model, d, s.q.as_slice(), s.v.as_slice()).is_ok());
        time!("crba", |s, d| alg::crba(&model, d, s.q.as_slice()).is_ok());
        time!("aba", |s, d| alg::aba(&model, d, s.q.as_slice(), s.v.as_slice(), s.a.as_slice()).is_ok());
        time!("jacobians", |s, d| alg::compute_joint_jacobians(&model, d, s.q.as_slice()).is_ok());
        time!("com", |s, d| alg::center_of_mass(&model, d, s.q.as_slice()).is_ok());
        time!("com_jacobian", |s, d| alg::com_jacobian(&model, d, s.q.as_slice()).is_ok());
        time!("centroidal_momentum", |s, d| alg::centroidal_momentum(&model, d, s.q.as_slice(), s.v.as_slice())
            .is_ok());
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
