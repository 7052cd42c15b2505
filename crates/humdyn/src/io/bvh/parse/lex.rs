//! The BVH lexer: lines split into tokens (runs of non-space characters,
//! braces on their own) with their lines and columns, read one at a time
//! or up to the end of the current line.

use crate::io::Location;
use crate::io::bvh::BvhError;

/// A token: its text, line and (1-based, in characters) column.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tok<'a> {
    pub(super) text: &'a str,
    pub(super) line: u32,
    pub(super) col: u32,
}

/// Splits one line into tokens: runs of non-space characters, with `{` and
/// `}` always tokens of their own. Columns count characters from 1.
pub(super) fn tokenize(text: &str, line: u32) -> Vec<Tok<'_>> {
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

/// The tokens of a file's lines, tokenized a line at a time.
pub(super) struct Lexer<'a> {
    pub(super) lines: Vec<&'a str>,
    /// Index of the next line to tokenize.
    next_line: usize,
    toks: Vec<Tok<'a>>,
    pos: usize,
}

impl<'a> Lexer<'a> {
    pub(super) fn new(lines: Vec<&'a str>) -> Self {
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

    pub(super) fn next(&mut self) -> Option<Tok<'a>> {
        let t = self.peek()?;
        self.pos += 1;
        Some(t)
    }

    /// The next token if it is on the line of the last token returned.
    pub(super) fn peek_on_line(&self) -> Option<Tok<'a>> {
        self.toks.get(self.pos).copied()
    }

    pub(super) fn next_on_line(&mut self) -> Option<Tok<'a>> {
        let t = self.peek_on_line()?;
        self.pos += 1;
        Some(t)
    }

    /// The number of the last line (for errors at the end of the file).
    pub(super) fn last_line(&self) -> u32 {
        self.lines.len().max(1) as u32
    }
}

/// A token for messages: quoted, or the end of the line.
pub(super) fn found(t: Option<Tok>) -> String {
    match t {
        Some(t) => format!("\"{}\"", t.text),
        None => "the end of the line".to_string(),
    }
}

/// A finite number, or an error naming `what`.
pub(super) fn number(file: &str, t: Tok, what: &str) -> Result<f64, BvhError> {
    match t.text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(BvhError::NotANumber {
            at: Location::new(file, t.line, t.col),
            what: what.to_string(),
            token: t.text.to_string(),
        }),
    }
}
