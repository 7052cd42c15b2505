//! Landmarks and the marker names they go by: names matched without
//! regard to case or punctuation (`R.ASIS` = `RASI` = `asis_r`), the side
//! read from the name.

/// Landmarks and the names they go by, normalised (lower case, letters and
/// digits only), without the side, in order of preference.
pub(super) const ASIS: &[&str] = &["asis", "asi", "ias"];
pub(super) const PSIS: &[&str] = &["psis", "psi", "ips"];
pub(super) const SACRUM: &[&str] = &["vsacral", "sacr", "sacrum", "sacral", "sac", "s2"];
pub(super) const KNEE_LAT: &[&str] =
    &["kneelat", "latknee", "kneelateral", "lateralknee", "lfe", "lfc", "kne", "knee", "latepicondyle"];
pub(super) const KNEE_MED: &[&str] =
    &["kneemed", "medknee", "kneemedial", "medialknee", "mfe", "mfc", "fme", "medepicondyle"];
pub(super) const ANKLE_LAT: &[&str] = &[
    "anklelat",
    "latankle",
    "anklelateral",
    "lateralankle",
    "lmal",
    "latmal",
    "lateralmalleolus",
    "fal",
    "lm",
    "ank",
    "ankle",
];
pub(super) const ANKLE_MED: &[&str] =
    &["anklemed", "medankle", "anklemedial", "medialankle", "mmal", "medmal", "medialmalleolus", "tam", "mm", "med"];
pub(super) const HEEL: &[&str] = &["heel", "hee", "cal", "calc", "fcc"];
pub(super) const TOE_TIP: &[&str] = &["toetip", "ttip", "tt", "hallux"];
/// Plug-in Gait's toe marker: the second metatarsal head.
pub(super) const TOE_MT2: &[&str] = &["toe", "mt2", "met2", "sm2"];
pub(super) const C7: &[&str] = &["c7", "cv7", "c7spine", "vc7"];
pub(super) const ACROMION: &[&str] = &["acromium", "acromion", "acr", "sho", "shoulder", "ac"];
pub(super) const ELBOW_LAT: &[&str] =
    &["elbowlat", "latelbow", "elbowlateral", "lateralelbow", "hle", "elb", "elbow", "le"];
pub(super) const ELBOW_MED: &[&str] = &["elbowmed", "medelbow", "elbowmedial", "medialelbow", "hme", "melb", "me"];
pub(super) const WRIST_LAT: &[&str] = &["wristlat", "wristradial", "wra", "rsp", "radialstyloid", "wrist"];
pub(super) const WRIST_MED: &[&str] = &["wristmed", "wristulnar", "wrb", "usp", "ulnarstyloid"];
pub(super) const THIGH: &[&str] = &["thigh", "thi", "femur", "fem"];
pub(super) const SHANK: &[&str] = &["shank", "tibia", "tib", "shin", "calf"];
pub(super) const FOOT: &[&str] = &["heel", "hee", "midfoot", "toe", "met", "foot"];

pub(super) fn normalise(s: &str) -> String {
    s.chars().filter(|c| c.is_ascii_alphanumeric()).map(|c| c.to_ascii_lowercase()).collect()
}

/// The side a raw marker name says (`R.Knee`, `RKNE`, `Right_knee`,
/// `knee_r`) and the normalised name without it.
fn side_and_base(raw: &str) -> (Option<char>, String) {
    let lower = raw.to_ascii_lowercase();
    for (word, side) in [("right", 'r'), ("left", 'l')] {
        if lower.starts_with(word) {
            return (Some(side), normalise(&raw[word.len()..]));
        }
    }
    let chars: Vec<char> = raw.chars().collect();
    if chars.len() >= 2 && matches!(chars[0], 'r' | 'R' | 'l' | 'L') {
        let next = chars[1];
        if !next.is_ascii_alphanumeric() || (chars[0].is_ascii_uppercase() && next.is_ascii_uppercase()) {
            return (Some(chars[0].to_ascii_lowercase()), normalise(&raw[1..]));
        }
    }
    if chars.len() >= 3 {
        let (last, sep) = (chars[chars.len() - 1], chars[chars.len() - 2]);
        if matches!(last, 'r' | 'R' | 'l' | 'L') && !sep.is_ascii_alphanumeric() {
            return (Some(last.to_ascii_lowercase()), normalise(&raw[..raw.len() - 1]));
        }
    }
    (None, normalise(raw))
}

/// A list of marker names to look landmarks up in.
pub(super) struct Names {
    raw: Vec<String>,
    /// (side, normalised name without the side, normalised whole name).
    parsed: Vec<(Option<char>, String, String)>,
}

impl Names {
    pub(super) fn new(raw: Vec<String>) -> Self {
        let parsed = raw
            .iter()
            .map(|r| {
                let (s, b) = side_and_base(r);
                (s, b, normalise(r))
            })
            .collect();
        Names { raw, parsed }
    }

    /// The first marker (in `bases` order) of that side (or without side)
    /// whose name is one of `bases`; then, for names whose side the case
    /// does not show (`rasi`), the side's letter before or after the base.
    pub(super) fn find(&self, side: Option<char>, bases: &[&str]) -> Option<usize> {
        for base in bases {
            for (i, (s, b, whole)) in self.parsed.iter().enumerate() {
                let hit = match side {
                    Some(_) => *s == side && b == base,
                    None => whole == base || (s.is_none() && b == base),
                };
                if hit {
                    return Some(i);
                }
            }
        }
        let c = side?;
        bases.iter().find_map(|base| {
            let (before, after) = (format!("{c}{base}"), format!("{base}{c}"));
            self.parsed.iter().position(|(s, _, whole)| s.is_none() && (*whole == before || *whole == after))
        })
    }

    /// The markers of that side whose name contains one of `words`, except
    /// those in `except`.
    pub(super) fn cluster(&self, side: char, words: &[&str], except: &[Option<usize>]) -> Vec<usize> {
        (0..self.raw.len())
            .filter(|&i| {
                let (s, b, _) = &self.parsed[i];
                *s == Some(side) && words.iter().any(|w| b.contains(w)) && !except.contains(&Some(i))
            })
            .collect()
    }
}
