//! Any text given to the TRC reader yields marker trajectories or an
//! error, never a panic; the averages of every marker are finite or absent.
#![no_main]

use humdyn::io::trc::parse_str;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(trc) = parse_str(text, "fuzz.trc") {
        let m = &trc.markers;
        assert_eq!(m.times.len(), m.nframes());
        for name in &m.names {
            if let Some(p) = m.mean_position(name) {
                assert!(p.iter().all(|v| v.is_finite()));
            }
        }
    }
});
