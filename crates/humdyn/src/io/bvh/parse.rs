//! The BVH reader: a lexer over lines, the hierarchy's blocks, the motion
//! section, and the file's length unit (given or guessed from the rest
//! skeleton's size).

use super::{Bvh, BvhError};
use crate::io::{LengthUnit, Location};
use crate::motion::{Channel, SkeletalJoint, SkeletalMotion};
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::Path;

/// The length unit of a BVH file (BVH files do not say).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BvhUnits {
    /// Guess from the rest skeleton's size: its largest extent along a
    /// world axis (joints and end sites at zero channels) up to 3 units is
    /// taken as metres, above 3 as centimetres, above 500 as millimetres.
    Auto,
    /// Metres.
    Metres,
    /// Centimetres (Mixamo, most exporters).
    Centimetres,
    /// Millimetres.
    Millimetres,
    /// Inches.
    Inches,
}

impl BvhUnits {
    /// The unit for a skeleton whose rest pose spans `extent` file units.
    pub fn resolve(self, extent: f64) -> LengthUnit {
        match self {
            BvhUnits::Metres => LengthUnit::Metres,
            BvhUnits::Centimetres => LengthUnit::Centimetres,
            BvhUnits::Millimetres => LengthUnit::Millimetres,
            BvhUnits::Inches => LengthUnit::Inches,
            BvhUnits::Auto if extent > 500.0 => LengthUnit::Millimetres,
            BvhUnits::Auto if extent > 3.0 => LengthUnit::Centimetres,
            BvhUnits::Auto => LengthUnit::Metres,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Tok<'a> {
    text: &'a str,
    line: u32,
    col: u32,
}

/// Splits one line into tokens: runs of non-space characters, with `{` and
/// `}` always tokens of their own. Columns count characters from 1.
fn tokenize(text: &str, line: u32) -> Vec<Tok<'_>> {
    let mut out = vec![];
    let mut start: Option<(usize, u32)> = None;
    let mut col = 0u32;
    for (b, ch) in text.char_indices() {
        col += 1;
        let brace = ch == '{' || ch == '}';
        if ch.is_whitespace() || brace {
            if let Some((s, c)) = start.take() {
                out.push(Tok { text: &text[s..b], line, col: c });
            }
            if brace {
                out.push(Tok { text: &text[b..b + 1], line, col });
            }
        } else if start.is_none() {
            start = Some((b, col));
        }
    }
    if let Some((s, c)) = start {
        out.push(Tok { text: &text[s..], line, col: c });
    }
    out
}

struct Lexer<'a> {
    lines: Vec<&'a str>,
    /// Index of the next line to tokenize.
    next_line: usize,
    toks: Vec<Tok<'a>>,
    pos: usize,
}

impl<'a> Lexer<'a> {
    fn new(lines: Vec<&'a str>) -> Self {
        Self { lines, next_line: 0, toks: vec![], pos: 0 }
    }

    fn fill(&mut self) -> bool {
        while self.pos >= self.toks.len() {
            if self.next_line >= self.lines.len() {
                return false;
            }
            self.toks = tokenize(self.lines[self.next_line], self.next_line as u32 + 1);
            self.pos = 0;
            self.next_line += 1;
        }
        true
    }

    fn peek(&mut self) -> Option<Tok<'a>> {
        if self.fill() { Some(self.toks[self.pos]) } else { None }
    }

    fn next(&mut self) -> Option<Tok<'a>> {
        let t = self.peek()?;
        self.pos += 1;
        Some(t)
    }

    /// The next token if it is on the line of the last token returned.
    fn peek_on_line(&self) -> Option<Tok<'a>> {
        self.toks.get(self.pos).copied()
    }

    fn next_on_line(&mut self) -> Option<Tok<'a>> {
        let t = self.peek_on_line()?;
        self.pos += 1;
        Some(t)
    }

    /// The number of the last line (for errors at the end of the file).
    fn last_line(&self) -> u32 {
        self.lines.len().max(1) as u32
    }
}

fn found(t: Option<Tok>) -> String {
    match t {
        Some(t) => format!("\"{}\"", t.text),
        None => "the end of the line".to_string(),
    }
}

/// A finite number, or an error naming `what`.
fn number(file: &str, t: Tok, what: &str) -> Result<f64, BvhError> {
    match t.text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(BvhError::NotANumber {
            at: Location::new(file, t.line, t.col),
            what: what.to_string(),
            token: t.text.to_string(),
        }),
    }
}

/// An open block of the hierarchy.
struct Open {
    /// The joint it belongs to (for an end site, the joint that owns it).
    joint: usize,
    end_site: bool,
    line: u32,
    offset: Option<Vector3<f64>>,
    channels_line: Option<u32>,
}

/// The hierarchy as it is read: the joints so far and the open blocks.
struct Hierarchy<'f> {
    file: &'f str,
    joints: Vec<SkeletalJoint>,
    /// Each joint name's line.
    names: HashMap<String, u32>,
    stack: Vec<Open>,
}

impl<'f> Hierarchy<'f> {
    fn at(&self, t: Tok) -> Location {
        Location::new(self.file, t.line, t.col)
    }

    fn syntax(&self, t: Tok, expected: impl Into<String>) -> BvhError {
        BvhError::Syntax { at: self.at(t), expected: expected.into(), found: found(Some(t)) }
    }

    /// What may come next where we are, for messages.
    fn expected_here(&self) -> String {
        match self.stack.last() {
            None if self.joints.is_empty() => "`ROOT`".to_string(),
            None => "`ROOT` or `MOTION`".to_string(),
            Some(o) if o.end_site => "`OFFSET` or `}` in an End Site".to_string(),
            Some(o) => {
                format!("`OFFSET`, `CHANNELS`, `JOINT`, `End Site` or `}}` in joint \"{}\"", self.joints[o.joint].name)
            }
        }
    }

    /// `ROOT name {` or `JOINT name {`: the name is the rest of the line up
    /// to a brace.
    fn open_joint(&mut self, lx: &mut Lexer, t: Tok, root: bool) -> Result<(), BvhError> {
        let allowed = if root { self.stack.is_empty() } else { self.stack.last().is_some_and(|o| !o.end_site) };
        if !allowed {
            let expected = match self.stack.last() {
                Some(o) if root => closing(o, &self.joints),
                _ => self.expected_here(),
            };
            return Err(self.syntax(t, expected));
        }
        let mut parts = vec![];
        while let Some(n) = lx.peek_on_line() {
            if n.text == "{" || n.text == "}" {
                break;
            }
            parts.push(n.text);
            lx.next_on_line();
        }
        if parts.is_empty() {
            let next = lx.peek_on_line();
            return Err(BvhError::Syntax {
                at: next.map_or(self.at(t), |n| self.at(n)),
                expected: format!("a joint name after `{}`", t.text),
                found: found(next),
            });
        }
        let name = parts.join(" ");
        if let Some(&first_line) = self.names.get(&name) {
            return Err(BvhError::DuplicateJoint { at: self.at(t), name, first_line });
        }
        self.expect_open(lx, &format!("`{{` opening {} \"{name}\"", t.text))?;
        self.names.insert(name.clone(), t.line);
        let parent = self.stack.last().map(|o| o.joint);
        self.joints.push(SkeletalJoint { name, parent, offset: Vector3::zeros(), channels: vec![], end_site: None });
        let joint = self.joints.len() - 1;
        self.stack.push(Open { joint, end_site: false, line: t.line, offset: None, channels_line: None });
        Ok(())
    }

    fn expect_open(&self, lx: &mut Lexer, expected: &str) -> Result<(), BvhError> {
        match lx.next() {
            Some(b) if b.text == "{" => Ok(()),
            Some(b) => Err(self.syntax(b, expected)),
            None => Err(BvhError::UnexpectedEnd {
                at: Location::new(self.file, lx.last_line(), 0),
                expected: expected.to_string(),
            }),
        }
    }

    /// `End Site {` (the `Site` may be missing).
    fn open_end_site(&mut self, lx: &mut Lexer, t: Tok) -> Result<(), BvhError> {
        let Some(owner) = self.stack.last().filter(|o| !o.end_site).map(|o| o.joint) else {
            return Err(self.syntax(t, self.expected_here()));
        };
        if let Some(s) = lx.peek_on_line()
            && s.text.eq_ignore_ascii_case("SITE")
        {
            lx.next_on_line();
        }
        self.expect_open(lx, "`{` opening an End Site")?;
        if self.joints[owner].end_site.is_some() {
            let message = format!("joint \"{}\" has a second End Site", self.joints[owner].name);
            return Err(BvhError::Structure { at: self.at(t), message });
        }
        self.stack.push(Open { joint: owner, end_site: true, line: t.line, offset: None, channels_line: None });
        Ok(())
    }

    /// `OFFSET x y z`, on one line.
    fn offset(&mut self, lx: &mut Lexer, t: Tok) -> Result<(), BvhError> {
        let Some(o) = self.stack.last() else { return Err(self.syntax(t, self.expected_here())) };
        let name = &self.joints[o.joint].name;
        let what = if o.end_site {
            format!("the End Site OFFSET of joint \"{name}\"")
        } else {
            format!("the OFFSET of joint \"{name}\"")
        };
        if o.offset.is_some() {
            return Err(BvhError::Structure { at: self.at(t), message: format!("a second OFFSET: {what}") });
        }
        let mut v = Vector3::zeros();
        for k in 0..3 {
            match lx.next_on_line() {
                Some(n) if n.text != "{" && n.text != "}" => v[k] = number(self.file, n, &what)?,
                n => {
                    return Err(BvhError::Syntax {
                        at: n.map_or(Location::new(self.file, t.line, 0), |n| self.at(n)),
                        expected: format!("3 numbers after OFFSET ({what})"),
                        found: format!("{k} number{} and then {}", if k == 1 { "" } else { "s" }, found(n)),
                    });
                }
            }
        }
        if let Some(extra) = lx.peek_on_line().filter(|e| e.text != "}") {
            return Err(self.syntax(extra, format!("the end of the line after the 3 numbers of {what}")));
        }
        if let Some(o) = self.stack.last_mut() {
            o.offset = Some(v);
        }
        Ok(())
    }

    /// `CHANNELS n c1 ... cn`, on one line.
    fn channels(&mut self, lx: &mut Lexer, t: Tok) -> Result<(), BvhError> {
        let Some(o) = self.stack.last() else { return Err(self.syntax(t, self.expected_here())) };
        let name = self.joints[o.joint].name.clone();
        let channels_error = |at: Location, message: String| BvhError::Channels { at, message };
        if o.end_site {
            let message = format!("an End Site (of joint \"{name}\") cannot have CHANNELS");
            return Err(BvhError::Structure { at: self.at(t), message });
        }
        if let Some(l) = o.channels_line {
            let message = format!("a second CHANNELS line in joint \"{name}\" (the first is on line {l})");
            return Err(BvhError::Structure { at: self.at(t), message });
        }
        let count = match lx.next_on_line() {
            Some(n) => n.text.parse::<usize>().map_err(|_| {
                channels_error(
                    self.at(n),
                    format!(
                        "expected the number of channels of joint \"{name}\" (0 to 6) after CHANNELS, found \"{}\"",
                        n.text
                    ),
                )
            })?,
            None => {
                let message = format!(
                    "expected the number of channels of joint \"{name}\" after CHANNELS, found the end of the line"
                );
                return Err(channels_error(self.at(t), message));
            }
        };
        let mut channels = vec![];
        while let Some(n) = lx.peek_on_line().filter(|n| n.text != "{" && n.text != "}") {
            lx.next_on_line();
            let Some(c) = Channel::from_name(n.text) else {
                return Err(BvhError::UnknownChannel { at: self.at(n), name: n.text.to_string() });
            };
            if channels.contains(&c) {
                return Err(channels_error(
                    self.at(n),
                    format!("joint \"{name}\" lists the channel {} twice", c.name()),
                ));
            }
            channels.push(c);
        }
        if channels.len() != count {
            let message = format!("CHANNELS of joint \"{name}\" says {count} channels but lists {}", channels.len());
            return Err(channels_error(self.at(t), message));
        }
        if let Some(o) = self.stack.last_mut() {
            o.channels_line = Some(t.line);
            let j = o.joint;
            self.joints[j].channels = channels;
        }
        Ok(())
    }

    /// `}`: closes the innermost block, which must have had an `OFFSET`.
    fn close(&mut self, t: Tok) -> Result<(), BvhError> {
        let Some(o) = self.stack.pop() else {
            return Err(BvhError::Syntax {
                at: self.at(t),
                expected: self.expected_here(),
                found: "\"}\" closing nothing".into(),
            });
        };
        let name = &self.joints[o.joint].name;
        let Some(offset) = o.offset else {
            let what = if o.end_site {
                format!("the End Site of joint \"{name}\" (line {})", o.line)
            } else {
                format!("joint \"{name}\" (line {})", o.line)
            };
            return Err(BvhError::Structure { at: self.at(t), message: format!("{what} has no OFFSET") });
        };
        let j = &mut self.joints[o.joint];
        if o.end_site {
            j.end_site = Some(offset);
        } else {
            j.offset = offset;
        }
        Ok(())
    }
}

/// Reads the hierarchy up to and including `MOTION`; returns the joints
/// (in file units) and the line of `MOTION`.
fn parse_hierarchy(lx: &mut Lexer, file: &str) -> Result<(Vec<SkeletalJoint>, u32), BvhError> {
    let end =
        |lx: &Lexer, expected: String| BvhError::UnexpectedEnd { at: Location::new(file, lx.last_line(), 0), expected };
    let mut h = Hierarchy { file, joints: vec![], names: HashMap::new(), stack: vec![] };
    match lx.next() {
        Some(t) if t.text.eq_ignore_ascii_case("HIERARCHY") => {}
        Some(t) => return Err(h.syntax(t, "`HIERARCHY` at the start of the file")),
        None => return Err(end(lx, "`HIERARCHY` at the start of the file".into())),
    }
    loop {
        let Some(t) = lx.next() else {
            let expected = match h.stack.last() {
                Some(o) => closing(o, &h.joints),
                None => h.expected_here(),
            };
            return Err(end(lx, expected));
        };
        match t.text.to_ascii_uppercase().as_str() {
            "ROOT" => h.open_joint(lx, t, true)?,
            "JOINT" => h.open_joint(lx, t, false)?,
            "END" => h.open_end_site(lx, t)?,
            "OFFSET" => h.offset(lx, t)?,
            "CHANNELS" => h.channels(lx, t)?,
            "}" => h.close(t)?,
            "MOTION" => {
                if let Some(o) = h.stack.last() {
                    return Err(h.syntax(t, closing(o, &h.joints)));
                }
                if h.joints.is_empty() {
                    return Err(h.syntax(t, "`ROOT`"));
                }
                if let Some(extra) = lx.peek_on_line() {
                    return Err(h.syntax(extra, "the end of the line after MOTION"));
                }
                return Ok((h.joints, t.line));
            }
            _ => return Err(h.syntax(t, h.expected_here())),
        }
    }
}

/// Reads the motion section (the lines after `MOTION`): `Frames:`,
/// `Frame Time:` and one line of `nch` numbers per frame. Returns the
/// frame time and the rows (file units, degrees).
fn parse_motion(
    lines: &[&str],
    first: usize,
    file: &str,
    joints: &[SkeletalJoint],
) -> Result<(f64, Vec<Vec<f64>>), BvhError> {
    let nch: usize = joints.iter().map(|j| j.channels.len()).sum();
    let mut frames_decl: Option<(usize, u32)> = None;
    let mut frame_time: Option<f64> = None;
    let mut rows: Vec<Vec<f64>> = vec![];
    let labels: Vec<(usize, Channel)> =
        joints.iter().enumerate().flat_map(|(i, j)| j.channels.iter().map(move |&c| (i, c))).collect();
    let quoted = |v: &str| if v.is_empty() { "nothing".to_string() } else { format!("\"{v}\"") };
    for (k, raw) in lines.iter().enumerate().skip(first) {
        let line = k as u32 + 1;
        let toks = tokenize(raw, line);
        if toks.is_empty() {
            continue;
        }
        if frames_decl.is_none() || frame_time.is_none() {
            match motion_keyword(raw) {
                Some((MotionKey::FrameTime, value, col)) => match value.parse::<f64>() {
                    Ok(dt) if dt.is_finite() && dt > 0.0 => frame_time = Some(dt),
                    _ => return Err(BvhError::FrameTime { at: Location::new(file, line, col), found: quoted(value) }),
                },
                Some((MotionKey::Frames, value, col)) => match value.parse::<usize>() {
                    Ok(n) => frames_decl = Some((n, line)),
                    Err(_) => {
                        return Err(BvhError::Syntax {
                            at: Location::new(file, line, col),
                            expected: "the number of frames (a non-negative integer) after `Frames:`".into(),
                            found: quoted(value),
                        });
                    }
                },
                None => {
                    let expected = if frames_decl.is_none() { "`Frames: <count>`" } else { "`Frame Time: <seconds>`" };
                    return Err(BvhError::Syntax {
                        at: Location::new(file, line, toks[0].col),
                        expected: expected.into(),
                        found: found(Some(toks[0])),
                    });
                }
            }
            continue;
        }
        let (declared, declared_line) = frames_decl.unwrap_or((0, 0));
        if rows.len() >= declared || nch == 0 {
            return Err(BvhError::FrameCount {
                at: Location::new(file, line, 0),
                declared_line,
                declared,
                found: rows.len() + 1,
            });
        }
        if toks.len() != nch {
            return Err(BvhError::FrameValues {
                at: Location::new(file, line, 0),
                frame: rows.len() + 1,
                expected: nch,
                found: toks.len(),
            });
        }
        let mut row = Vec::with_capacity(nch);
        for (i, t) in toks.iter().enumerate() {
            match t.text.parse::<f64>() {
                Ok(x) if x.is_finite() => row.push(x),
                _ => {
                    let (j, c) = labels[i];
                    return Err(BvhError::NotANumber {
                        at: Location::new(file, t.line, t.col),
                        what: format!("frame {}, channel {} ({} {})", rows.len() + 1, i + 1, joints[j].name, c.name()),
                        token: t.text.to_string(),
                    });
                }
            }
        }
        rows.push(row);
    }
    let last = lines.len().max(1) as u32;
    let end = |expected: &str| BvhError::UnexpectedEnd { at: Location::new(file, last, 0), expected: expected.into() };
    let Some((declared, declared_line)) = frames_decl else { return Err(end("`Frames: <count>`")) };
    let Some(frame_time) = frame_time else { return Err(end("`Frame Time: <seconds>`")) };
    if nch == 0 {
        // a skeleton without channels: empty frames (bounded, so that a
        // huge count cannot exhaust memory)
        const MAX: usize = 1 << 24;
        if declared > MAX {
            return Err(BvhError::Structure {
                at: Location::new(file, declared_line, 0),
                message: format!("expected at most {MAX} frames for a hierarchy without channels, found {declared}"),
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
/// Reads a BVH file from its text. `file` names it in error messages;
/// `units` is the file's length unit (or [`BvhUnits::Auto`]). Lengths are
/// converted to metres, angles to radians.
pub fn parse_str(text: &str, file: &str, units: BvhUnits) -> Result<Bvh, BvhError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines: Vec<&str> = text.split('\n').collect();
    // a final line break ends the last line, it does not start another
    if lines.last() == Some(&"") {
        lines.pop();
    }
    let mut lx = Lexer::new(lines);
    let (joints, motion_line) = parse_hierarchy(&mut lx, file)?;
    let (frame_time, frames) = parse_motion(&lx.lines, motion_line as usize, file, &joints)?;
    let mut motion = SkeletalMotion { joints, frame_time, frames };
    // units: from the rest skeleton's extent
    let unit = units.resolve(rest_extent(&motion));
    let s = unit.metres();
    for j in &mut motion.joints {
        j.offset *= s;
        if let Some(e) = &mut j.end_site {
            *e *= s;
        }
    }
    let factors: Vec<f64> = motion
        .joints
        .iter()
        .flat_map(|j| j.channels.iter().map(|c| if c.is_rotation() { std::f64::consts::PI / 180.0 } else { s }))
        .collect();
    for row in &mut motion.frames {
        for (x, f) in row.iter_mut().zip(&factors) {
            *x *= f;
        }
    }
    Ok(Bvh { motion, unit })
}

/// What closes an open block, for messages.
fn closing(o: &Open, joints: &[SkeletalJoint]) -> String {
    let name = joints.get(o.joint).map_or("", |j| j.name.as_str());
    if o.end_site {
        format!("`}}` closing the End Site of joint \"{name}\" opened on line {}", o.line)
    } else {
        format!("`}}` closing joint \"{name}\" opened on line {}", o.line)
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

/// The rest skeleton's largest extent along a world axis, file units.
fn rest_extent(motion: &SkeletalMotion) -> f64 {
    let Some(x) = motion.rest_transforms() else { return 0.0 };
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for (j, t) in motion.joints.iter().zip(&x) {
        let mut points = vec![t.trans];
        if let Some(e) = j.end_site {
            points.push(t.act_point(&e));
        }
        for p in points {
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
    }
    let d = hi - lo;
    if d.iter().all(|v| v.is_finite()) { d.max() } else { 0.0 }
}

/// Reads a BVH file from disk (see [`parse_str`]); errors name the path.
pub fn read_file(path: &Path, units: BvhUnits) -> Result<Bvh, BvhError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| BvhError::Io { file: name.clone(), message: e.to_string() })?;
    parse_str(&text, &name, units)
}
