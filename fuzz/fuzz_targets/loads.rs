//! Any text given to the OpenSim external-loads (.xml) reader yields a value or an error,
//! never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let _ = humdyn::io::loads::parse_str(text);
});
