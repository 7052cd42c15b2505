//! Any text given to the scenario reader yields a scenario or an error
//! naming what is wrong, never a panic (the files it names are looked up
//! next to the working directory and are usually missing: an error too).
#![no_main]

use humdyn::scenario::{Scenario, parse};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // parsing and resolving, and the key lines of what the resolver refuses
    if let Ok(spec) = parse(text) {
        let _ = Scenario::from_spec(&spec, std::path::Path::new("."));
    }
    let _ = Scenario::from_text(text, std::path::Path::new("."));
});
