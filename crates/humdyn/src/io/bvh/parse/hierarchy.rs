//! The BVH hierarchy: the nested `ROOT`/`JOINT` and `End Site` blocks
//! with their `OFFSET` and `CHANNELS` lines, read up to `MOTION`.

use super::lex::{Lexer, Tok, found, number};
use crate::io::Location;
use crate::io::bvh::BvhError;
use crate::motion::{Channel, SkeletalJoint};
use nalgebra::Vector3;
use std::collections::HashMap;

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
pub(super) fn parse_hierarchy(lx: &mut Lexer, file: &str) -> Result<(Vec<SkeletalJoint>, u32), BvhError> {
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

/// What closes an open block, for messages.
fn closing(o: &Open, joints: &[SkeletalJoint]) -> String {
    let name = joints.get(o.joint).map_or("", |j| j.name.as_str());
    if o.end_site {
        format!("`}}` closing the End Site of joint \"{name}\" opened on line {}", o.line)
    } else {
        format!("`}}` closing joint \"{name}\" opened on line {}", o.line)
    }
}
