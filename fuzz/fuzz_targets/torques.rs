//! Any text given to the torque-table reader yields a table or an error,
//! never a panic; a table that reads gives finite forces at any time.
#![no_main]

use humdyn::human::{HumanOptions, Sex, human};
use humdyn::io::torques::parse_torques;
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static MODEL: OnceLock<humdyn::model::Model> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let model = MODEL.get_or_init(|| human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human"));
    if let Ok(table) = parse_torques(text, model) {
        let mut tau = vec![0.0; model.nv()];
        for t in [-1.0, 0.0, 0.5, 1e9] {
            table.add_into(t, &mut tau);
        }
        assert!(tau.iter().all(|x| x.is_finite()));
    }
});
