//! Any text given to the BVH reader yields a motion or an error, never a
//! panic; a motion that reads survives forward kinematics, a write and
//! re-read with the same shape, and retargeting onto the human model.
#![no_main]

use humdyn::human::{HumanOptions, Sex, human};
use humdyn::io::bvh::{BvhUnits, parse_str, write_bvh};
use humdyn::motion::retarget::{RetargetOptions, retarget};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

static MODEL: OnceLock<humdyn::model::Model> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let model = MODEL.get_or_init(|| human(&HumanOptions::new(1.75, 70.0, Sex::Male)).expect("human"));
    for units in [BvhUnits::Auto, BvhUnits::Metres] {
        let Ok(bvh) = parse_str(text, "fuzz.bvh", units) else { continue };
        let motion = &bvh.motion;
        for f in 0..motion.nframes().min(8) {
            assert!(motion.global_positions(f).is_some());
            let _ = motion.end_site_positions(f);
        }
        // the written text reads back to the same hierarchy (values may
        // overflow at the edge of the f64 range, which is an error, not a panic)
        if let Ok(again) = parse_str(&write_bvh(&bvh), "again.bvh", BvhUnits::Metres) {
            assert_eq!(again.motion.joints.len(), motion.joints.len());
            assert_eq!(again.motion.nframes(), motion.nframes());
        }
        if motion.nframes() <= 64 {
            let _ = retarget(motion, model, &RetargetOptions::default());
        }
    }
});
