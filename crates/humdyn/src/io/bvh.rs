//! BVH (Biovision hierarchy) motion files: a reader, a writer, and the
//! forward kinematics of the skeleton they describe.
//!
//! A BVH file has two parts. `HIERARCHY` lists the joints as nested
//! `ROOT`/`JOINT` blocks, each with an `OFFSET` (the joint's origin in its
//! parent's frame), a `CHANNELS` line (which of `Xposition Yposition
//! Zposition Xrotation Yrotation Zrotation` the motion gives, in which
//! order), child joints and `End Site` blocks (a leaf's tip). `MOTION` gives
//! `Frames:`, `Frame Time:` and one line per frame holding every joint's
//! channel values, joints in file order.
//!
//! Conventions (see `docs/mocap.md`):
//!
//! - **Rotation order.** The channels' order is the order of intrinsic
//!   rotations: channels `c1 c2 c3` give `R = R_c1(a1) · R_c2(a2) · R_c3(a3)`
//!   (for `Zrotation Xrotation Yrotation`, `R = Rz Rx Ry`). Position channels
//!   may stand anywhere in the list; their order does not matter.
//! - **Local transform.** `translate(OFFSET + position channels) · R`: the
//!   joint frame in its parent's frame. At zero channels every joint frame
//!   is parallel to the file's world frame (the rest pose is in the offsets).
//! - **Units.** Lengths are in the file's unit ([`BvhUnits`]; [`Bvh`] holds
//!   metres), angles in degrees in the file and radians in [`Bvh`].
//! - **World frame** of the file, Y up by BVH custom (nothing here depends
//!   on it; retargeting takes the up and forward axes as parameters).
//!
//! The reader accepts any whitespace (tabs, CRLF, a byte-order mark),
//! keywords in any case, braces on their own lines or not, joint names
//! with spaces, several roots, any subset and order of channels per joint.
//! It never panics: every error names the file, line, column (where one
//! token is at fault), what was expected and what was found.
//!
//! ```
//! use humdyn::io::bvh::{BvhUnits, parse_str, write_bvh};
//! let text = "HIERARCHY\nROOT Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 90 0 0\n";
//! let bvh = parse_str(text, "hips.bvh", BvhUnits::Centimetres).unwrap();
//! assert_eq!(bvh.joints[0].name, "Hips");
//! assert!((bvh.joints[0].offset.y - 0.9).abs() < 1e-15); // metres
//! assert!((bvh.frames[0][3] - std::f64::consts::FRAC_PI_2).abs() < 1e-15); // radians
//! let again = parse_str(&write_bvh(&bvh), "again.bvh", BvhUnits::Auto).unwrap();
//! assert!((again.frames[0][3] - bvh.frames[0][3]).abs() < 1e-12);
//! ```

use crate::spatial::Transform;
use crate::spatial::rotation::{Axis, rot_axis};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// A place in a text file: the file's name, a 1-based line and column (0
/// when not meaningful). Displayed as `file:line:column`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file's name or path as the caller gave it.
    pub file: String,
    /// 1-based line, 0 when the error is about the whole file.
    pub line: u32,
    /// 1-based column (in characters), 0 when the error is about a line.
    pub column: u32,
}

impl Location {
    pub(crate) fn new(file: &str, line: u32, column: u32) -> Self {
        Self { file: file.to_string(), line, column }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        Ok(())
    }
}

/// Why a BVH file could not be read. Every variant carries its
/// [`Location`]; the message says what was expected and what was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BvhError {
    /// A token that does not belong where it stands (a missing brace, an
    /// unknown keyword, a missing `HIERARCHY` ...).
    #[error("{at}: expected {expected}, found {found}")]
    Syntax {
        /// Where.
        at: Location,
        /// What the grammar allows here.
        expected: String,
        /// What the file holds instead.
        found: String,
    },
    /// The file ends inside the hierarchy or before the motion.
    #[error("{at}: the file ends here, expected {expected}")]
    UnexpectedEnd {
        /// The file's last line.
        at: Location,
        /// What is missing (e.g. the `}` closing a joint opened on line N).
        expected: String,
    },
    /// A token that should be a finite number.
    #[error("{at}: expected a number for {what}, found \"{token}\"")]
    NotANumber {
        /// Where the token starts.
        at: Location,
        /// What the number is (e.g. `OFFSET of joint "Hips"`, or
        /// `frame 3, channel 7 (LeftLeg Xrotation)`).
        what: String,
        /// The token as written.
        token: String,
    },
    /// A channel name that is not one of the six.
    #[error(
        "{at}: unknown channel \"{name}\", expected one of Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation"
    )]
    UnknownChannel {
        /// Where the name stands.
        at: Location,
        /// The name as written.
        name: String,
    },
    /// A `CHANNELS` line whose count disagrees with its list, or that
    /// lists a channel twice, or gives more than six.
    #[error("{at}: {message}")]
    Channels {
        /// The `CHANNELS` keyword or the faulty name.
        at: Location,
        /// What is wrong, with the numbers.
        message: String,
    },
    /// Two joints with one name.
    #[error("{at}: a second joint named \"{name}\" (the first is on line {first_line})")]
    DuplicateJoint {
        /// The second joint's name.
        at: Location,
        /// The name.
        name: String,
        /// The line of the first joint of that name.
        first_line: u32,
    },
    /// A joint or end site that breaks a structural rule (no `OFFSET`, two
    /// `OFFSET`s, two end sites ...).
    #[error("{at}: {message}")]
    Structure {
        /// Where.
        at: Location,
        /// What is wrong.
        message: String,
    },
    /// A frame line with the wrong number of values.
    #[error("{at}: frame {frame} has {found} values, expected {expected} (one per channel of the hierarchy)")]
    FrameValues {
        /// The frame's line.
        at: Location,
        /// 1-based frame number.
        frame: usize,
        /// The hierarchy's channel count.
        expected: usize,
        /// The values on the line.
        found: usize,
    },
    /// `Frames:` disagrees with the frame lines that follow.
    #[error("{at}: `Frames:` on line {declared_line} declares {declared} frame{}, the file has {found}", plural(*declared))]
    FrameCount {
        /// The first extra frame line, or the file's last line when frames
        /// are missing.
        at: Location,
        /// The line of `Frames:`.
        declared_line: u32,
        /// The count declared.
        declared: usize,
        /// The frame lines present (counted up to the first extra one).
        found: usize,
    },
    /// A frame time that is not a positive finite number.
    #[error("{at}: expected a positive frame time (s), found {found}")]
    FrameTime {
        /// Where the value stands.
        at: Location,
        /// The value as written.
        found: String,
    },
    /// The file could not be read.
    #[error("{file}: cannot read the file: {message}")]
    Io {
        /// The path.
        file: String,
        /// The system's message.
        message: String,
    },
}

impl BvhError {
    /// The 1-based line of the error (0 for an unreadable file).
    pub fn line(&self) -> u32 {
        self.location().map_or(0, |l| l.line)
    }

    /// The 1-based column of the error (0 when it concerns a whole line).
    pub fn column(&self) -> u32 {
        self.location().map_or(0, |l| l.column)
    }

    /// Where the error is (`None` for an unreadable file).
    pub fn location(&self) -> Option<&Location> {
        match self {
            BvhError::Syntax { at, .. }
            | BvhError::UnexpectedEnd { at, .. }
            | BvhError::NotANumber { at, .. }
            | BvhError::UnknownChannel { at, .. }
            | BvhError::Channels { at, .. }
            | BvhError::DuplicateJoint { at, .. }
            | BvhError::Structure { at, .. }
            | BvhError::FrameValues { at, .. }
            | BvhError::FrameCount { at, .. }
            | BvhError::FrameTime { at, .. } => Some(at),
            BvhError::Io { .. } => None,
        }
    }
}

/// `"s"` unless `n` is 1.
fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// A unit of length of a motion file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LengthUnit {
    /// Millimetres (0.001 m).
    Millimetres,
    /// Centimetres (0.01 m).
    Centimetres,
    /// Metres.
    Metres,
    /// Inches (0.0254 m).
    Inches,
}

impl LengthUnit {
    /// The unit's length in metres.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::Millimetres => 0.001,
            LengthUnit::Centimetres => 0.01,
            LengthUnit::Metres => 1.0,
            LengthUnit::Inches => 0.0254,
        }
    }

    /// The unit's symbol: `mm`, `cm`, `m` or `in`.
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Millimetres => "mm",
            LengthUnit::Centimetres => "cm",
            LengthUnit::Metres => "m",
            LengthUnit::Inches => "in",
        }
    }
}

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

/// One BVH channel: a translation along or a rotation about an axis of the
/// joint's parent frame (translations) or of the moving frame (rotations).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(clippy::enum_variant_names)]
pub enum Channel {
    /// Translation along x (m in [`Bvh`]).
    Xposition,
    /// Translation along y (m).
    Yposition,
    /// Translation along z (m).
    Zposition,
    /// Rotation about x (rad in [`Bvh`], degrees in files).
    Xrotation,
    /// Rotation about y (rad).
    Yrotation,
    /// Rotation about z (rad).
    Zrotation,
}

impl Channel {
    /// The six channels.
    pub const ALL: [Channel; 6] = [
        Channel::Xposition,
        Channel::Yposition,
        Channel::Zposition,
        Channel::Xrotation,
        Channel::Yrotation,
        Channel::Zrotation,
    ];

    /// The channel's axis.
    pub fn axis(self) -> Axis {
        match self {
            Channel::Xposition | Channel::Xrotation => Axis::X,
            Channel::Yposition | Channel::Yrotation => Axis::Y,
            Channel::Zposition | Channel::Zrotation => Axis::Z,
        }
    }

    /// Whether the channel is a rotation.
    pub fn is_rotation(self) -> bool {
        matches!(self, Channel::Xrotation | Channel::Yrotation | Channel::Zrotation)
    }

    /// The name as BVH files write it, e.g. `Zrotation`.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// Parses a channel name in any case (`Xrotation`, `XROTATION`).
    pub fn from_name(s: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.name().eq_ignore_ascii_case(s))
    }
}

/// One joint of a BVH hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    /// The joint's name as written (unique in the file).
    pub name: String,
    /// The parent joint's index in [`Bvh::joints`] (`None` for a root).
    /// Parents precede their children.
    pub parent: Option<usize>,
    /// The joint's origin in its parent's frame at zero channels (the
    /// `OFFSET`), m; for a root, in the world frame of the file.
    pub offset: Vector3<f64>,
    /// The joint's channels in file order: the order of its values in each
    /// frame, and for the rotations the order of the intrinsic rotations.
    pub channels: Vec<Channel>,
    /// The `End Site` offset in this joint's frame, m, for a leaf.
    pub end_site: Option<Vector3<f64>>,
}

/// A BVH file's content in SI units: the skeleton and its motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// The joints in file order (depth first, parents before children).
    pub joints: Vec<BvhJoint>,
    /// Time between frames, s.
    pub frame_time: f64,
    /// The motion: `frames[f]` holds frame `f`'s channel values
    /// ([`Bvh::channel_count`] of them), joint after joint in the order of
    /// `joints`, each joint's in the order of its `channels`; positions in
    /// m, rotations in rad.
    pub frames: Vec<Vec<f64>>,
    /// The unit of lengths in the file read (and the one [`write_bvh`]
    /// writes).
    pub unit: LengthUnit,
}

impl Bvh {
    /// Number of frames.
    pub fn nframes(&self) -> usize {
        self.frames.len()
    }

    /// Number of channel values per frame (all joints' channels).
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }

    /// Index in a frame row of each joint's first channel (one per joint).
    pub fn channel_starts(&self) -> Vec<usize> {
        let mut start = 0;
        self.joints
            .iter()
            .map(|j| {
                let s = start;
                start += j.channels.len();
                s
            })
            .collect()
    }

    /// The index of the joint with this name (exact match).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The times of the frames, s: `f · frame_time`.
    pub fn times(&self) -> Vec<f64> {
        (0..self.frames.len()).map(|f| f as f64 * self.frame_time).collect()
    }

    /// The placement of joint `joint`'s frame in its parent's frame (the
    /// world frame of the file for a root) at frame `frame`:
    /// `translate(offset + position channels) · R_c1 R_c2 R_c3`, m. `None`
    /// when the joint or frame does not exist or the frame row is too short.
    pub fn local_transform(&self, joint: usize, frame: usize) -> Option<Transform<f64>> {
        let row = self.frames.get(frame)?;
        let start = self.channel_starts().get(joint).copied()?;
        self.local_from_values(joint, row.get(start..start + self.joints[joint].channels.len())?)
    }

    /// The local placement of `joint` for its own channel values `values`
    /// (one per channel, m and rad).
    fn local_from_values(&self, joint: usize, values: &[f64]) -> Option<Transform<f64>> {
        let j = self.joints.get(joint)?;
        if values.len() != j.channels.len() {
            return None;
        }
        let mut trans = j.offset;
        let mut rot = Matrix3::identity();
        for (&c, &v) in j.channels.iter().zip(values) {
            if c.is_rotation() {
                rot *= rot_axis(c.axis(), v);
            } else {
                trans[c.axis().index()] += v;
            }
        }
        Some(Transform::new(rot, trans))
    }

    /// The world placements (world frame of the file, m) of every joint's
    /// frame for one row of channel values (all joints, m and rad). `None`
    /// when the row has the wrong length or a parent does not precede its
    /// child.
    pub fn pose_transforms(&self, values: &[f64]) -> Option<Vec<Transform<f64>>> {
        if values.len() != self.channel_count() {
            return None;
        }
        let mut out: Vec<Transform<f64>> = Vec::with_capacity(self.joints.len());
        let mut start = 0;
        for (i, j) in self.joints.iter().enumerate() {
            let n = j.channels.len();
            let local = self.local_from_values(i, &values[start..start + n])?;
            start += n;
            let world = match j.parent {
                None => local,
                Some(p) if p < i => out[p] * local,
                Some(_) => return None,
            };
            out.push(world);
        }
        Some(out)
    }

    /// The world placements of every joint's frame at frame `frame`
    /// (forward kinematics in the file's world frame, m).
    pub fn global_transforms(&self, frame: usize) -> Option<Vec<Transform<f64>>> {
        self.pose_transforms(self.frames.get(frame)?)
    }

    /// The world placements of every joint's frame at zero channels (the
    /// rest pose the offsets describe; every frame parallel to the world).
    pub fn rest_transforms(&self) -> Option<Vec<Transform<f64>>> {
        self.pose_transforms(&vec![0.0; self.channel_count()])
    }

    /// The world positions (m, world frame of the file) of every joint at
    /// frame `frame`.
    pub fn global_positions(&self, frame: usize) -> Option<Vec<Vector3<f64>>> {
        Some(self.global_transforms(frame)?.into_iter().map(|t| t.trans).collect())
    }

    /// The world positions (m) of the end sites at frame `frame`, one entry
    /// per joint (`None` for joints without an end site).
    pub fn end_site_positions(&self, frame: usize) -> Option<Vec<Option<Vector3<f64>>>> {
        let x = self.global_transforms(frame)?;
        Some(self.joints.iter().zip(&x).map(|(j, t)| j.end_site.map(|e| t.act_point(&e))).collect())
    }
}

// ---------------------------------------------------------------------------
// lexer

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
    joints: Vec<BvhJoint>,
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
        self.joints.push(BvhJoint { name, parent, offset: Vector3::zeros(), channels: vec![], end_site: None });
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
fn parse_hierarchy(lx: &mut Lexer, file: &str) -> Result<(Vec<BvhJoint>, u32), BvhError> {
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
    joints: &[BvhJoint],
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
    let mut bvh = Bvh { joints, frame_time, frames, unit: LengthUnit::Metres };
    // units: from the rest skeleton's extent
    let unit = units.resolve(rest_extent(&bvh));
    let s = unit.metres();
    for j in &mut bvh.joints {
        j.offset *= s;
        if let Some(e) = &mut j.end_site {
            *e *= s;
        }
    }
    let factors: Vec<f64> = bvh
        .joints
        .iter()
        .flat_map(|j| j.channels.iter().map(|c| if c.is_rotation() { std::f64::consts::PI / 180.0 } else { s }))
        .collect();
    for row in &mut bvh.frames {
        for (x, f) in row.iter_mut().zip(&factors) {
            *x *= f;
        }
    }
    bvh.unit = unit;
    Ok(bvh)
}

/// What closes an open block, for messages.
fn closing(o: &Open, joints: &[BvhJoint]) -> String {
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
fn rest_extent(bvh: &Bvh) -> f64 {
    let Some(x) = bvh.rest_transforms() else { return 0.0 };
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for (j, t) in bvh.joints.iter().zip(&x) {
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

/// Writes a BVH file: the hierarchy (depth first from each root, children
/// in index order, tabs for indentation) and the motion, lengths in
/// `bvh.unit`, angles in degrees, every number with the shortest decimal
/// form that reads back to the same `f64` (so that reading the text again
/// gives the same values to rounding in the unit conversions, ~1e-15
/// relative). Joints not reachable from a root (a parent index that does
/// not exist) are left out.
pub fn write_bvh(bvh: &Bvh) -> String {
    use std::fmt::Write;
    let s = bvh.unit.metres();
    let mut out = String::from("HIERARCHY\n");
    let n = bvh.joints.len();
    let mut children: Vec<Vec<usize>> = vec![vec![]; n];
    let mut roots = vec![];
    for (i, j) in bvh.joints.iter().enumerate() {
        match j.parent {
            None => roots.push(i),
            Some(p) if p < n && p != i => children[p].push(i),
            Some(_) => {}
        }
    }
    let num = |x: f64| format!("{x}");
    let vec3 = |v: &Vector3<f64>| format!("{} {} {}", num(v.x / s), num(v.y / s), num(v.z / s));
    // explicit stack: (joint, depth, opening?)
    let mut order = vec![];
    let mut stack: Vec<(usize, usize, bool)> = roots.iter().rev().map(|&r| (r, 0, true)).collect();
    let mut visited = vec![false; n];
    while let Some((i, depth, open)) = stack.pop() {
        let ind = "\t".repeat(depth);
        if !open {
            if let Some(e) = bvh.joints[i].end_site {
                let _ = writeln!(out, "{ind}\tEnd Site\n{ind}\t{{\n{ind}\t\tOFFSET {}\n{ind}\t}}", vec3(&e));
            }
            let _ = writeln!(out, "{ind}}}");
            continue;
        }
        if visited[i] {
            continue;
        }
        visited[i] = true;
        order.push(i);
        let j = &bvh.joints[i];
        let kw = if depth == 0 { "ROOT" } else { "JOINT" };
        let _ = writeln!(out, "{ind}{kw} {}\n{ind}{{\n{ind}\tOFFSET {}", j.name, vec3(&j.offset));
        let names: Vec<&str> = j.channels.iter().map(|c| c.name()).collect();
        let _ = writeln!(
            out,
            "{ind}\tCHANNELS {}{}{}",
            names.len(),
            if names.is_empty() { "" } else { " " },
            names.join(" ")
        );
        stack.push((i, depth, false));
        for &c in children[i].iter().rev() {
            stack.push((c, depth + 1, true));
        }
    }
    let starts = bvh.channel_starts();
    let _ = writeln!(out, "MOTION\nFrames: {}\nFrame Time: {}", bvh.frames.len(), num(bvh.frame_time));
    for row in &bvh.frames {
        let mut line = String::new();
        for &i in &order {
            let j = &bvh.joints[i];
            for (k, c) in j.channels.iter().enumerate() {
                let v = row.get(starts[i] + k).copied().unwrap_or(0.0);
                let v = if c.is_rotation() { v.to_degrees() } else { v / s };
                if !line.is_empty() {
                    line.push(' ');
                }
                line.push_str(&num(v));
            }
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}
