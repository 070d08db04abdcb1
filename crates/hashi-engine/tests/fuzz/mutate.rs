//! Mutations of seed inputs, decided by `arbitrary`: a case is a base input and a stream of
//! decision bytes; `arbitrary::Unstructured` turns the bytes into a list of [`Mutation`]s
//! (derived with `#[derive(Arbitrary)]`), applied in order. Byte-level mutations (flips,
//! deletions, insertions, splices with another seed) reach the lexers; token- and line-level
//! ones (numbers replaced by 0, -1, 1e308, nan, huge integers; strings by paths and
//! oddities; lines dropped, duplicated or swapped; tables dropped or duplicated) keep the text
//! well-formed enough to reach the checks behind the syntax.

use arbitrary::{Arbitrary, Unstructured};

/// The largest mutated input (bytes).
pub const MAX_INPUT: usize = 1 << 20;

/// A number written in place of another.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum NumberChoice {
    /// `0`
    Zero,
    /// `-1`
    MinusOne,
    /// `1`
    One,
    /// `2`
    Two,
    /// `0.5`
    Half,
    /// `-0.0`
    NegativeZero,
    /// `1e308`
    Huge,
    /// `-1e308`
    NegativeHuge,
    /// `1e999` (out of f64's range)
    Overflow,
    /// `nan`
    Nan,
    /// `inf`
    Inf,
    /// `-inf`
    NegativeInf,
    /// `5e-324`
    Subnormal,
    /// `1e-31` (just under the magnitude rule)
    Tiny,
    /// `1e16` (the magnitude rule's bound)
    Bound,
    /// `1.0000001e16`
    AboveBound,
    /// `9007199254740993` (2^53 + 1)
    AboveExactInteger,
    /// `9223372036854775807`
    I64Max,
    /// `-9223372036854775808`
    I64Min,
    /// `18446744073709551616` (u64 overflow)
    U64Overflow,
    /// `4294967296` (u32 overflow)
    U32Overflow,
    /// `65536`
    U16Overflow,
    /// The number negated.
    Negate,
    /// The number with digits appended (a tenfold to thousandfold count).
    Grow(u8),
    /// A small integer.
    Small(i8),
    /// A float from its bits.
    Bits(u64),
}

impl NumberChoice {
    fn text(self, old: &str) -> String {
        match self {
            NumberChoice::Zero => "0".into(),
            NumberChoice::MinusOne => "-1".into(),
            NumberChoice::One => "1".into(),
            NumberChoice::Two => "2".into(),
            NumberChoice::Half => "0.5".into(),
            NumberChoice::NegativeZero => "-0.0".into(),
            NumberChoice::Huge => "1e308".into(),
            NumberChoice::NegativeHuge => "-1e308".into(),
            NumberChoice::Overflow => "1e999".into(),
            NumberChoice::Nan => "nan".into(),
            NumberChoice::Inf => "inf".into(),
            NumberChoice::NegativeInf => "-inf".into(),
            NumberChoice::Subnormal => "5e-324".into(),
            NumberChoice::Tiny => "1e-31".into(),
            NumberChoice::Bound => "1e16".into(),
            NumberChoice::AboveBound => "1.0000001e16".into(),
            NumberChoice::AboveExactInteger => "9007199254740993".into(),
            NumberChoice::I64Max => "9223372036854775807".into(),
            NumberChoice::I64Min => "-9223372036854775808".into(),
            NumberChoice::U64Overflow => "18446744073709551616".into(),
            NumberChoice::U32Overflow => "4294967296".into(),
            NumberChoice::U16Overflow => "65536".into(),
            NumberChoice::Negate => match old.strip_prefix('-') {
                Some(rest) => rest.to_string(),
                None => format!("-{old}"),
            },
            NumberChoice::Grow(digits) => format!("{old}{}", "0".repeat(usize::from(digits % 3 + 1))),
            NumberChoice::Small(value) => value.to_string(),
            NumberChoice::Bits(bits) => format!("{:?}", f64::from_bits(bits)),
        }
    }
}

/// A string literal's new content.
#[derive(Arbitrary, Clone, Copy, Debug)]
pub enum StringChoice {
    /// Empty.
    Empty,
    /// A single space.
    Space,
    /// `/dev/zero` (not a regular file).
    DevZero,
    /// `.` (a directory).
    Dot,
    /// `/` (the root directory).
    Root,
    /// A file that is not of the format.
    WrongFile(u8),
    /// A file that does not exist.
    Missing,
    /// A long string.
    Long(u16),
    /// Non-ASCII text.
    Unicode,
    /// An escaped control character.
    Control,
    /// A comma, a quote and a line break.
    Separators,
    /// A field path with an index far out of range.
    FarIndex,
}

impl StringChoice {
    fn text(self) -> String {
        match self {
            StringChoice::Empty => String::new(),
            StringChoice::Space => " ".into(),
            StringChoice::DevZero => "/dev/zero".into(),
            StringChoice::Dot => ".".into(),
            StringChoice::Root => "/".into(),
            StringChoice::WrongFile(pick) => [
                "meshes/deck-plate.msh",
                "vehicles/kim2003-two-axle.toml",
                "kim2003-ch4-girder-beam.toml",
                "kim2003-ch4-deck-impact-mcs.toml",
                "expected.json",
                "../Cargo.toml",
                "fuzz-input.toml",
            ][usize::from(pick % 7)]
            .into(),
            StringChoice::Missing => "no such file.toml".into(),
            StringChoice::Long(length) => "x".repeat(usize::from(length % 5000) + 1),
            StringChoice::Unicode => "ü😀\u{202e}".into(),
            StringChoice::Control => "\\u0000\\t\\r".into(),
            StringChoice::Separators => ",\\\"\\n".into(),
            StringChoice::FarIndex => "vehicles[18446744073709551615].speed_kmh".into(),
        }
    }
}

/// One edit of the input. Positions are taken modulo the input's length.
#[derive(Arbitrary, Clone, Debug)]
pub enum Mutation {
    /// Flips one bit.
    FlipBit { at: u32, bit: u8 },
    /// Sets a byte to one that matters to the syntax.
    SetByte { at: u32, pick: u8 },
    /// Deletes up to 64 bytes.
    DeleteRange { at: u32, length: u8 },
    /// Inserts bytes.
    InsertBytes { at: u32, bytes: Vec<u8> },
    /// Copies a range of the input elsewhere in it.
    DuplicateRange { from: u32, length: u16, to: u32 },
    /// Replaces a range by a range of another input of the corpus.
    Splice { other: u16, from: u32, length: u16, at: u32, replaced: u16 },
    /// Replaces the `which`-th number.
    ReplaceNumber { which: u16, with: NumberChoice },
    /// Replaces the content of the `which`-th string literal.
    ReplaceString { which: u16, with: StringChoice },
    /// Removes a line.
    DropLine { line: u16 },
    /// Copies a line elsewhere.
    DuplicateLine { line: u16, to: u16 },
    /// Swaps two lines.
    SwapLines { a: u16, b: u16 },
    /// Copies a table (a `[header]` and its lines) to the end.
    DuplicateTable { which: u16 },
    /// Removes a table.
    DropTable { which: u16 },
    /// Cuts the input.
    Truncate { at: u32 },
}

/// Bytes that matter to TOML, CSV and Gmsh syntax.
const SPECIAL_BYTES: &[u8] = b"\0\n\r\t \"'[]{}=,.-+#$0123456789e\\\xff\x80";

fn index(at: u32, length: usize) -> usize {
    if length == 0 { 0 } else { at as usize % length }
}

/// Byte ranges of number tokens: a digit (or a sign before one) not inside a word.
fn number_spans(data: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < data.len() {
        let starts = data[i].is_ascii_digit()
            || (matches!(data[i], b'-' | b'+') && data.get(i + 1).is_some_and(u8::is_ascii_digit));
        let in_word = i > 0 && (data[i - 1].is_ascii_alphanumeric() || data[i - 1] == b'_');
        if starts && !in_word {
            let start = i;
            i += 1;
            while i < data.len() && (data[i].is_ascii_alphanumeric() || matches!(data[i], b'.' | b'_' | b'+' | b'-')) {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte ranges of the contents of basic string literals on one line.
fn string_spans(data: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut open: Option<usize> = None;
    for (i, byte) in data.iter().enumerate() {
        match (byte, open) {
            (b'"', None) => open = Some(i + 1),
            (b'"', Some(start)) if data[i - 1] != b'\\' => {
                spans.push((start, i));
                open = None;
            }
            (b'\n', _) => open = None,
            _ => {}
        }
    }
    spans
}

/// Line ranges (each with its newline).
fn line_spans(data: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for (i, byte) in data.iter().enumerate() {
        if *byte == b'\n' {
            spans.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < data.len() {
        spans.push((start, data.len()));
    }
    spans
}

/// Table ranges: from a line starting with `[` to the next such line.
fn table_spans(data: &[u8]) -> Vec<(usize, usize)> {
    let lines = line_spans(data);
    let headers: Vec<usize> = lines
        .iter()
        .filter(|(start, end)| data[*start..*end].iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'['))
        .map(|(start, _)| *start)
        .collect();
    headers.iter().enumerate().map(|(i, start)| (*start, headers.get(i + 1).copied().unwrap_or(data.len()))).collect()
}

fn pick(spans: &[(usize, usize)], which: u16) -> Option<(usize, usize)> {
    if spans.is_empty() { None } else { Some(spans[usize::from(which) % spans.len()]) }
}

/// Applies one mutation; `corpus` gives splices their other inputs.
pub fn apply(data: &mut Vec<u8>, mutation: &Mutation, corpus: &[Vec<u8>]) {
    let length = data.len();
    match mutation {
        Mutation::FlipBit { at, bit } => {
            if length > 0 {
                data[index(*at, length)] ^= 1 << (bit % 8);
            }
        }
        Mutation::SetByte { at, pick } => {
            if length > 0 {
                data[index(*at, length)] = SPECIAL_BYTES[usize::from(*pick) % SPECIAL_BYTES.len()];
            }
        }
        Mutation::DeleteRange { at, length: count } => {
            let start = index(*at, length);
            let end = (start + usize::from(*count % 64) + 1).min(length);
            data.drain(start..end);
        }
        Mutation::InsertBytes { at, bytes } => {
            let start = index(*at, length + 1);
            data.splice(start..start, bytes.iter().copied());
        }
        Mutation::DuplicateRange { from, length: count, to } => {
            let start = index(*from, length);
            let end = (start + usize::from(*count)).min(length);
            let copy = data[start..end].to_vec();
            let to = index(*to, length + 1);
            data.splice(to..to, copy);
        }
        Mutation::Splice { other, from, length: count, at, replaced } => {
            let Some(other) = corpus.get(usize::from(*other) % corpus.len().max(1)) else { return };
            let start = index(*from, other.len());
            let end = (start + usize::from(*count)).min(other.len());
            let at = index(*at, length + 1);
            let cut = (at + usize::from(*replaced % 256)).min(length);
            data.splice(at..cut, other[start..end].iter().copied());
        }
        Mutation::ReplaceNumber { which, with } => {
            if let Some((start, end)) = pick(&number_spans(data), *which) {
                let old = String::from_utf8_lossy(&data[start..end]).to_string();
                data.splice(start..end, with.text(&old).into_bytes());
            }
        }
        Mutation::ReplaceString { which, with } => {
            if let Some((start, end)) = pick(&string_spans(data), *which) {
                data.splice(start..end, with.text().into_bytes());
            }
        }
        Mutation::DropLine { line } => {
            if let Some((start, end)) = pick(&line_spans(data), *line) {
                data.drain(start..end);
            }
        }
        Mutation::DuplicateLine { line, to } => {
            let lines = line_spans(data);
            if let (Some((start, end)), Some((to, _))) = (pick(&lines, *line), pick(&lines, *to)) {
                let mut copy = data[start..end].to_vec();
                if copy.last() != Some(&b'\n') {
                    copy.push(b'\n');
                }
                data.splice(to..to, copy);
            }
        }
        Mutation::SwapLines { a, b } => {
            let lines = line_spans(data);
            if let (Some(a), Some(b)) = (pick(&lines, *a), pick(&lines, *b)) {
                let (first, second) = if a.0 <= b.0 { (a, b) } else { (b, a) };
                if first.1 <= second.0 {
                    let mut out = data[..first.0].to_vec();
                    out.extend_from_slice(&data[second.0..second.1]);
                    out.extend_from_slice(&data[first.1..second.0]);
                    out.extend_from_slice(&data[first.0..first.1]);
                    out.extend_from_slice(&data[second.1..]);
                    *data = out;
                }
            }
        }
        Mutation::DuplicateTable { which } => {
            if let Some((start, end)) = pick(&table_spans(data), *which) {
                let copy = data[start..end].to_vec();
                if data.last().is_some_and(|b| *b != b'\n') {
                    data.push(b'\n');
                }
                data.extend_from_slice(&copy);
            }
        }
        Mutation::DropTable { which } => {
            if let Some((start, end)) = pick(&table_spans(data), *which) {
                data.drain(start..end);
            }
        }
        Mutation::Truncate { at } => data.truncate(index(*at, length + 1)),
    }
}

/// A mutated copy of `base`: 1 to 8 mutations (fewer when the decisions run out), or, one
/// time in 64, bytes straight from the decisions.
pub fn mutate(base: &[u8], corpus: &[Vec<u8>], decisions: &[u8]) -> Vec<u8> {
    let mut u = Unstructured::new(decisions);
    if u.ratio(1, 64).unwrap_or(false) {
        return u.bytes(u.len()).map(<[u8]>::to_vec).unwrap_or_default();
    }
    let mut data = base.to_vec();
    let count = u.int_in_range(1..=8).unwrap_or(1);
    for _ in 0..count {
        let Ok(mutation) = Mutation::arbitrary(&mut u) else { break };
        apply(&mut data, &mutation, corpus);
        data.truncate(MAX_INPUT);
    }
    data
}
