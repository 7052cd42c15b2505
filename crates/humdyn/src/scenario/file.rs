//! Reading a scenario file: its text parsed into a [`ScenarioSpec`] (an
//! unknown key, a wrong type or an unknown name is an error at its line
//! and column, naming the dotted key), and the line of a key the resolver
//! refuses, both from the TOML parser's spans.

use super::error::ResolveError;
use super::resolve::Scenario;
use super::spec::ScenarioSpec;
use crate::io::ImportError;
use std::path::Path;
use toml::de::{DeTable, DeValue};

impl Scenario {
    /// Reads and checks a scenario file; errors carry the file and the line
    /// of the offending key.
    pub fn from_file(path: &Path) -> Result<Scenario, ImportError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ImportError::at(0, 0, format!("cannot read the file: {e}")).in_file(file.clone()))?;
        // a model or torque file's error names its own file
        Scenario::from_text(&text, path.parent().unwrap_or(Path::new("")))
            .map_err(|e| if e.file.is_some() { e } else { e.in_file(file) })
    }

    /// Reads and checks a scenario file's text; relative paths are taken
    /// from `base`; errors carry the line of the offending key.
    pub fn from_text(text: &str, base: &Path) -> Result<Scenario, ImportError> {
        let spec = parse(text)?;
        Scenario::from_spec(&spec, base).map_err(|e| match e {
            ResolveError::Spec(e) => ImportError::at(line_of(text, &e.key), 0, e.to_string()),
            ResolveError::File(e) => e,
        })
    }
}

/// Parses a scenario file's text: unknown keys, wrong types and unknown
/// names are errors with their line and column, and the dotted key they
/// are at.
pub fn parse(text: &str) -> Result<ScenarioSpec, ImportError> {
    toml::from_str(text).map_err(|e| {
        let span = e.span();
        let (line, column) = span.as_ref().map_or((0, 0), |s| position(text, s.start));
        let message = match span.and_then(|s| key_at(text, s.start)) {
            Some(key) => format!("`{key}`: {}", e.message()),
            None => e.message().to_string(),
        };
        ImportError::at(line, column, message)
    })
}

/// 1-based line and column of byte `offset`.
fn position(text: &str, offset: usize) -> (u32, u32) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map(|l| l.chars().count()).unwrap_or(0) + 1;
    (line as u32, column as u32)
}

/// The dotted key (`environment.ball[0].mass`) whose key or value holds
/// byte `offset`: the innermost one.
fn key_at(text: &str, offset: usize) -> Option<String> {
    /// (span length, key) of the innermost entry found so far.
    fn walk(table: &DeTable, prefix: &str, offset: usize, best: &mut Option<(usize, String)>) {
        for (k, v) in table.iter() {
            let path = if prefix.is_empty() { k.get_ref().to_string() } else { format!("{prefix}.{}", k.get_ref()) };
            for span in [k.span(), v.span()] {
                if span.contains(&offset) && best.as_ref().is_none_or(|(len, _)| span.len() <= *len) {
                    *best = Some((span.len(), path.clone()));
                }
            }
            match v.get_ref() {
                DeValue::Table(t) => walk(t, &path, offset, best),
                DeValue::Array(a) => {
                    for (i, e) in a.iter().enumerate() {
                        let DeValue::Table(t) = e.get_ref() else { continue };
                        let path = format!("{path}[{i}]");
                        if e.span().contains(&offset) && best.as_ref().is_none_or(|(len, _)| e.span().len() <= *len) {
                            *best = Some((e.span().len(), path.clone()));
                        }
                        walk(t, &path, offset, best);
                    }
                }
                _ => {}
            }
        }
    }
    let doc = DeTable::parse(text).ok()?;
    let mut best = None;
    walk(doc.get_ref(), "", offset, &mut best);
    best.map(|(_, key)| key)
}

/// The line where the dotted key `dotted` (`section.key`,
/// `section.table.key`, `section.array[k].key`) is written; for a key not
/// written, the line of the deepest table on its way that is; 0 when not
/// even its section is.
pub(super) fn line_of(text: &str, dotted: &str) -> u32 {
    let Ok(doc) = DeTable::parse(text) else { return 0 };
    let mut table = doc.get_ref();
    let mut at = None;
    for segment in dotted.split('.') {
        let (name, index) = match segment.split_once('[') {
            Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (segment, None),
        };
        let Some((k, v)) = table.iter().find(|(k, _)| k.get_ref() == name) else { break };
        at = Some(k.span().start);
        let value = match (v.get_ref(), index) {
            (DeValue::Array(a), Some(i)) => match a.get(i) {
                Some(e) => {
                    at = Some(e.span().start);
                    e.get_ref()
                }
                None => break,
            },
            (value, _) => value,
        };
        let DeValue::Table(t) = value else { break };
        table = t;
    }
    at.map_or(0, |offset| position(text, offset).0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::ResolveError;

    #[test]
    fn keys_are_found_on_their_lines() {
        let text =
            "[body]\nhuman = { height = 9.0, mass = 70.0, sex = \"male\" }\n\n[simulation]\n# c\nduration = -1\n";
        assert_eq!(line_of(text, "simulation.duration"), 6);
        assert_eq!(line_of(text, "body.human"), 2);
        assert_eq!(line_of(text, "body.human.mass"), 2);
        // a key not written: the line of its table
        assert_eq!(line_of(text, "simulation.rate"), 4);
        assert_eq!(line_of(text, "initial.pose"), 0);
    }

    #[test]
    fn bad_values_name_their_key() {
        let cases = [
            ("[body]\n", "body"),
            ("[body]\nhuman = { height = 9.0, mass = 70.0, sex = \"male\" }\n", "body.human.height"),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[simulation]\nduration = 0\n",
                "simulation.duration",
            ),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[initial]\npose = \"sitting\"\n",
                "initial.pose",
            ),
            ("[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[initial]\nv = [1.0]\n", "initial.v"),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[output]\nstats = \"../x.json\"\n",
                "output.stats",
            ),
        ];
        let h = "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\", variants = [\"euler\"] }\n";
        let extra = [
            ("[actuation]\nlaw = \"computed-torque\"\n", "actuation.frequency"),
            ("[actuation]\nlaw = \"computed-torque\"\nfrequency = 5.0\nstiffness = 1.0\n", "actuation.stiffness"),
            ("[actuation]\nlaw = \"pd\"\nstiffness = -1.0\ndamping = 1.0\n", "actuation.stiffness"),
            ("[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\nmax_torque = 0.0\n", "actuation.max_torque"),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\njoint_max_torque = { elbow = 3.0 }\n",
                "actuation.joint_max_torque",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[actuation.reference]\ntimes = [0.0, 1.0]\ncoordinates = { root_qw = [1.0, 1.0] }\n",
                "actuation.reference",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[actuation.reference]\ntimes = [0.0, 1.0]\ncoordinates = { knee = [1.0, 1.0] }\n",
                "actuation.reference.coordinates",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[forces]\nhold_pose = { stiffness = 1.0, damping = 1.0 }\n",
                "actuation",
            ),
            (
                "[environment]\n[[environment.ball]]\nmass = -1.0\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\n",
                "environment.ball[0].mass",
            ),
            (
                "[environment]\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\nrestitution = 1.5\n",
                "environment.ball[0].restitution",
            ),
            (
                "[environment]\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\nimpact_speed = 3.0\n",
                "environment.ball[0].impact_speed",
            ),
            (
                "[[check]]\nname = \"x\"\ncolumn = \"flight_phases\"\nstatistic = \"value\"\nduring = \"flight\"\nmax = 1.0\n",
                "check[0].during",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\n[actuation.reference]\ntimes = [0.0, 1.0]\ncoordinates = { root_x = [0.0, 1.0] }\n",
                "actuation.reference.coordinates",
            ),
            (
                "[actuation]\nlaw = \"pd\"\nstiffness = 1.0\ndamping = 1.0\njoint_max_torque = { root = 3.0 }\n",
                "actuation.joint_max_torque",
            ),
            (
                "[initial]\nrandom_seed = 3\n[environment]\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [0.0, 0.0, 0.1]\n",
                "initial.random_seed",
            ),
        ];
        for (tail, key) in extra {
            let text = format!("{h}{tail}");
            let spec = parse(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
            match Scenario::from_spec(&spec, Path::new(".")) {
                Err(ResolveError::Spec(e)) => {
                    assert_eq!(e.key, key, "{text}: {e}");
                    assert!(line_of(&text, &e.key) > 0, "{text}: no line for {key}");
                }
                other => panic!("{text}: {other:?}"),
            }
        }
        for (text, key) in cases {
            let spec = parse(text).unwrap();
            match Scenario::from_spec(&spec, Path::new(".")) {
                Err(ResolveError::Spec(e)) => assert_eq!(e.key, key, "{text}: {e}"),
                other => panic!("{text}: {other:?}"),
            }
        }
    }

    #[test]
    fn balls_start_where_the_file_puts_them_with_one_ground_contact() {
        let text = "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[initial]\nq = QS\n[environment]\nsegments = true\n[[environment.ball]]\nmass = 0.4\nradius = 0.1\nposition = [1.0, 2.0, 0.5]\nvelocity = [3.0, 0.0, 0.0]\n";
        // from the pose (no q): the file's position
        let from_pose = text.replace("[initial]\nq = QS\n", "");
        let s = Scenario::from_spec(&parse(&from_pose).unwrap(), Path::new(".")).unwrap();
        let b = s.model.body_index("ball").unwrap();
        let (iq, iv) = (s.model.idx_q(b), s.model.idx_v(b));
        assert_eq!(&s.q0[iq..iq + 7], &[1.0, 2.0, 0.5, 1.0, 0.0, 0.0, 0.0]);
        assert_eq!(&s.v0[iv + 3..iv + 6], &[3.0, 0.0, 0.0]);
        let env = s.forces.contacts.as_ref().unwrap().environment();
        let on_ground: Vec<&str> = env.contacts.iter().filter(|c| c.body == b).map(|c| c.name.as_str()).collect();
        assert_eq!(on_ground, ["ball"], "one ground contact for the ball, not a segment's too");
    }

    #[test]
    fn unknown_names_are_errors_naming_their_key_line_and_choices() {
        let h = "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\", variants = [\"euler\"] }\n";
        let cases = [
            (format!("{h}[actuation]\nlaw = \"pid\"\n"), "actuation.law", 4, "\"pid\", expected pd or computed-torque"),
            (format!("{h}[environment]\nfeet = \"middle\"\n"), "environment.feet", 4, "\"left\" or \"right\""),
            (
                format!(
                    "{h}[[check]]\nname = \"x\"\ncolumn = \"com_z\"\nstatistic = \"max\"\nduring = \"night\"\nmax = 1.0\n"
                ),
                "check[0].during",
                7,
                "\"night\", expected flight or contact",
            ),
            (
                format!("{h}[[check]]\nname = \"x\"\ncolumn = \"com_z\"\nstatistic = \"median\"\nmax = 1.0\n"),
                "check[0].statistic",
                6,
                "expected min, max, mean, range, final, minima_per_cycle or value",
            ),
            (
                format!("{h}[simulation]\nintegrator = \"euler\"\n"),
                "simulation.integrator",
                4,
                "expected bdf, rk45 or semi-implicit",
            ),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"x\" }\n".to_string(),
                "body.human.sex",
                2,
                "\"x\", expected male or female",
            ),
            (
                "[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\", variants = [\"spring\"] }\n".to_string(),
                "body.human.variants",
                2,
                "expected rigid-spine",
            ),
        ];
        for (text, key, line, what) in cases {
            let e = parse(&text).unwrap_err();
            assert_eq!(e.line, line, "{text}: {e}");
            assert!(e.message.contains(&format!("`{key}`")) && e.message.contains(what), "{text}: {e}");
        }
    }

    #[test]
    fn unknown_keys_are_errors_with_their_line() {
        let e = parse("[body]\nhuman = { height = 1.7, mass = 70.0, sex = \"male\" }\n[simulation]\nduraton = 1\n")
            .unwrap_err();
        assert_eq!(e.line, 4, "{e}");
        assert!(e.message.contains("duraton"), "{e}");
    }
}
