//! The BVH motion section: `Frames:`, `Frame Time:` and one line of
//! channel values per frame.

use super::lex::{Tok, found, tokenize};
use crate::io::Location;
use crate::io::bvh::BvhError;
use crate::motion::{Channel, SkeletalJoint};

/// Reads the motion section (the lines after `MOTION`): `Frames:`,
/// `Frame Time:` and one line of `nch` numbers per frame. Returns the
/// frame time and the rows (file units, degrees).
pub(super) fn parse_motion(
    lines: &[&str],
    first: usize,
    file: &str,
    joints: &[SkeletalJoint],
) -> Result<(f64, Vec<Vec<f64>>), BvhError> {
    let mut m = Motion {
        file,
        joints,
        nch: joints.iter().map(|j| j.channels.len()).sum(),
        labels: joints.iter().enumerate().flat_map(|(i, j)| j.channels.iter().map(move |&c| (i, c))).collect(),
        frames_decl: None,
        frame_time: None,
        rows: vec![],
    };
    for (k, raw) in lines.iter().enumerate().skip(first) {
        let line = k as u32 + 1;
        let toks = tokenize(raw, line);
        if toks.is_empty() {
            continue;
        }
        if m.frames_decl.is_none() || m.frame_time.is_none() {
            m.keyword_line(raw, line, toks[0])?;
        } else {
            m.frame(line, &toks)?;
        }
    }
    m.finish(lines.len().max(1) as u32)
}

/// A value for messages: quoted, or "nothing".
fn quoted(v: &str) -> String {
    if v.is_empty() { "nothing".to_string() } else { format!("\"{v}\"") }
}

/// The motion section as it is read.
struct Motion<'a> {
    file: &'a str,
    joints: &'a [SkeletalJoint],
    /// The number of channels, values per frame.
    nch: usize,
    /// Each channel's joint and kind, for messages.
    labels: Vec<(usize, Channel)>,
    /// `Frames:` and its line.
    frames_decl: Option<(usize, u32)>,
    frame_time: Option<f64>,
    rows: Vec<Vec<f64>>,
}

impl Motion<'_> {
    /// A line before the frames: `Frames: n` or `Frame Time: t`, in either
    /// order (`first` is its first token).
    fn keyword_line(&mut self, raw: &str, line: u32, first: Tok) -> Result<(), BvhError> {
        let file = self.file;
        match motion_keyword(raw) {
            Some((MotionKey::FrameTime, value, col)) => match value.parse::<f64>() {
                Ok(dt) if dt.is_finite() && dt > 0.0 => self.frame_time = Some(dt),
                _ => return Err(BvhError::FrameTime { at: Location::new(file, line, col), found: quoted(value) }),
            },
            Some((MotionKey::Frames, value, col)) => match value.parse::<usize>() {
                Ok(n) => self.frames_decl = Some((n, line)),
                Err(_) => {
                    return Err(BvhError::Syntax {
                        at: Location::new(file, line, col),
                        expected: "the number of frames (a non-negative integer) after `Frames:`".into(),
                        found: quoted(value),
                    });
                }
            },
            None => {
                let expected = if self.frames_decl.is_none() { "`Frames: <count>`" } else { "`Frame Time: <seconds>`" };
                return Err(BvhError::Syntax {
                    at: Location::new(file, line, first.col),
                    expected: expected.into(),
                    found: found(Some(first)),
                });
            }
        }
        Ok(())
    }

    /// A frame's line: within the declared count, one finite number per
    /// channel.
    fn frame(&mut self, line: u32, toks: &[Tok]) -> Result<(), BvhError> {
        let (file, nch) = (self.file, self.nch);
        let (declared, declared_line) = self.frames_decl.unwrap_or((0, 0));
        if self.rows.len() >= declared || nch == 0 {
            return Err(BvhError::FrameCount {
                at: Location::new(file, line, 0),
                declared_line,
                declared,
                found: self.rows.len() + 1,
            });
        }
        if toks.len() != nch {
            return Err(BvhError::FrameValues {
                at: Location::new(file, line, 0),
                frame: self.rows.len() + 1,
                expected: nch,
                found: toks.len(),
            });
        }
        let mut row = Vec::with_capacity(nch);
        for (i, t) in toks.iter().enumerate() {
            match t.text.parse::<f64>() {
                Ok(x) if x.is_finite() => row.push(x),
                _ => {
                    let (j, c) = self.labels[i];
                    return Err(BvhError::NotANumber {
                        at: Location::new(file, t.line, t.col),
                        what: format!(
                            "frame {}, channel {} ({} {})",
                            self.rows.len() + 1,
                            i + 1,
                            self.joints[j].name,
                            c.name()
                        ),
                        token: t.text.to_string(),
                    });
                }
            }
        }
        self.rows.push(row);
        Ok(())
    }

    /// At the end of the file (`last` its last line): both keywords given
    /// and as many frames as declared (empty frames for a hierarchy without
    /// channels); the frame time and the rows.
    fn finish(self, last: u32) -> Result<(f64, Vec<Vec<f64>>), BvhError> {
        let file = self.file;
        let end =
            |expected: &str| BvhError::UnexpectedEnd { at: Location::new(file, last, 0), expected: expected.into() };
        let Some((declared, declared_line)) = self.frames_decl else { return Err(end("`Frames: <count>`")) };
        let Some(frame_time) = self.frame_time else { return Err(end("`Frame Time: <seconds>`")) };
        let mut rows = self.rows;
        if self.nch == 0 {
            // a skeleton without channels: empty frames (bounded, so that a
            // huge count cannot exhaust memory)
            const MAX: usize = 1 << 24;
            if declared > MAX {
                return Err(BvhError::Structure {
                    at: Location::new(file, declared_line, 0),
                    message: format!(
                        "expected at most {MAX} frames for a hierarchy without channels, found {declared}"
                    ),
                });
            }
            rows = vec![vec![]; declared];
        } else if rows.len() != declared {
            return Err(BvhError::FrameCount {
                at: Location::new(file, last, 0),
                declared_line,
                declared,
                found: rows.len(),
            });
        }
        Ok((frame_time, rows))
    }
}

#[derive(Clone, Copy, PartialEq)]
enum MotionKey {
    Frames,
    FrameTime,
}

/// Recognises `Frames: n` and `Frame Time: t` in any case, with or without
/// spaces around the colon; returns the value's text and its 1-based
/// column.
fn motion_keyword(raw: &str) -> Option<(MotionKey, &str, u32)> {
    let lead = raw.len() - raw.trim_start().len();
    let t = &raw[lead..];
    // ASCII lower-casing keeps byte positions
    let lower = t.to_ascii_lowercase();
    let (key, skip) = if lower.starts_with("frames") {
        (MotionKey::Frames, 6)
    } else if let Some(after) = lower.strip_prefix("frame") {
        let gap = after.len() - after.trim_start().len();
        if !after[gap..].starts_with("time") {
            return None;
        }
        (MotionKey::FrameTime, 5 + gap + 4)
    } else {
        return None;
    };
    let rest = &t[skip..];
    let v0 = rest.len() - rest.trim_start_matches(|c: char| c.is_whitespace() || c == ':').len();
    let value = rest[v0..].trim_end();
    let col = raw[..lead + skip + v0].chars().count() as u32 + 1;
    Some((key, value, col))
}
