//! Physical lines to logical lines: `&` continuation and triple-quote continuation.
//! Mirrors the reading loop of `Input::file()` in LAMMPS's `src/input.cpp`, byte for byte:
//! the joined text is what LAMMPS echoes to the log before parsing it.

/// One command line as LAMMPS sees it after joining continuations, before comment stripping.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogicalLine {
    /// The joined text, without the final newline (LAMMPS trims trailing white-space,
    /// except at end of file where the buffer is taken as is).
    pub text: String,
    /// 1-based number of the first physical line.
    pub first_line: usize,
    /// 1-based number of the last physical line that contributed to `text`.
    pub last_line: usize,
    /// For each byte of `text`: (physical line, 1-based column in chars) it came from.
    origins: Vec<(usize, usize)>,
}

impl LogicalLine {
    /// Maps a byte offset of `text` (or of a prefix of it, e.g. the comment-stripped line) back to
    /// `(line, column)`, both 1-based, the column counted in chars. Offsets at or past the end map
    /// just after the last character; offsets inside a multi-byte char map to that char.
    pub fn loc(&self, byte_offset: usize) -> (usize, usize) {
        if let Some(&o) = self.origins.get(byte_offset) {
            return o;
        }
        match self.origins.last() {
            Some(&(line, col)) => (line, col + 1),
            None => (self.first_line, 1),
        }
    }

    /// A logical line made of a single physical line (for tests and for `-var`-like text).
    pub fn single(text: &str, line: usize) -> LogicalLine {
        let mut origins = Vec::with_capacity(text.len());
        for (col, ch) in text.chars().enumerate() {
            for _ in 0..ch.len_utf8() {
                origins.push((line, col + 1));
            }
        }
        LogicalLine { text: text.to_string(), first_line: line, last_line: line, origins }
    }
}

/// C `isspace` in the "C" locale, which is what LAMMPS's trimming uses.
fn is_c_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | 0x0b | 0x0c | b'\r')
}

/// Non-overlapping occurrences of `"""` (LAMMPS's `Input::numtriple`).
fn count_triples(bytes: &[u8]) -> usize {
    let mut n = 0;
    let mut i = 0;
    while i + 3 <= bytes.len() {
        if &bytes[i..i + 3] == b"\"\"\"" {
            n += 1;
            i += 3;
        } else {
            i += 1;
        }
    }
    n
}

/// One physical line with its terminating `\n` (if any) and per-byte (line, column).
struct Physical<'a> {
    bytes: &'a [u8],
    number: usize,
}

/// Splits a whole deck into logical lines exactly as LAMMPS's reader joins them:
///
/// * a line whose last non-white-space byte is `&` continues: the next physical line is written
///   into the buffer *at the `&` position* (white-space before `&` kept, no separator added);
///   this happens before comment stripping, so a comment ending in `&` swallows the next line;
/// * while the number of `"""` read so far is odd, reading continues, keeping exactly one byte
///   after the last non-white-space byte (normally the `\n`, but a trailing blank if there was one:
///   LAMMPS's quirk, reproduced);
/// * white-space trimming looks back over the whole buffer, not just the last physical line;
/// * at end of file the buffer is taken as is (a dangling `&` stays in the text).
/// A deck file's bytes as text. LAMMPS reads bytes and never asks for UTF-8 (`Input::file`; its
/// `utils::utf8_subst` then turns a few known characters into ASCII and drops other lead bytes after the comment
/// is cut off), so a deck written in Latin-1 (`#Densité` in a French comment) runs there. Here: a UTF-8
/// byte-order mark at the top is dropped (LAMMPS makes it a blank), lines that are valid UTF-8 are kept as they
/// are, and a line that is not is read as Latin-1, one character per byte, so its words and columns stay where
/// they were and a `print` of it shows the accented letters (in UTF-8, where `lmp` writes its own mangled bytes).
pub fn decode_deck(bytes: &[u8]) -> String {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if let Ok(s) = std::str::from_utf8(bytes) {
        return s.to_string();
    }
    let mut out = String::with_capacity(bytes.len() + bytes.len() / 8);
    for line in bytes.split_inclusive(|&b| b == b'\n') {
        match std::str::from_utf8(line) {
            Ok(s) => out.push_str(s),
            Err(_) => out.extend(line.iter().map(|&b| char::from(b))),
        }
    }
    out
}

pub fn split_logical_lines(text: &str) -> Vec<LogicalLine> {
    let mut physical = Vec::new();
    let mut start = 0;
    let bytes = text.as_bytes();
    let mut number = 1;
    while start < bytes.len() {
        let end = match bytes[start..].iter().position(|&b| b == b'\n') {
            Some(p) => start + p + 1,
            None => bytes.len(),
        };
        physical.push(Physical { bytes: &bytes[start..end], number });
        number += 1;
        start = end;
    }

    let mut out = Vec::new();
    let mut next = 0;
    while next < physical.len() {
        // buf/origin emulate LAMMPS's `line` buffer; `m` is its write position.
        let mut buf: Vec<u8> = Vec::new();
        let mut origin: Vec<(usize, usize)> = Vec::new();
        let mut m = 0usize;
        let mut ntriple = 0usize;
        let first_line = physical[next].number;
        let mut last_line = first_line;
        loop {
            let Some(p) = physical.get(next) else {
                // End of file in the middle of a continuation: LAMMPS keeps the buffer untouched.
                break;
            };
            next += 1;
            last_line = p.number;
            buf.truncate(m);
            origin.truncate(m);
            let mstart = m;
            let seg = std::str::from_utf8(p.bytes).unwrap_or("");
            let mut col = 0;
            for ch in seg.chars() {
                col += 1;
                for _ in 0..ch.len_utf8() {
                    origin.push((p.number, col));
                }
            }
            buf.extend_from_slice(p.bytes);
            if buf.last() != Some(&b'\n') {
                // Last line of a file without a newline: LAMMPS takes it verbatim.
                break;
            }
            ntriple += count_triples(&buf[mstart..]);
            // Index of the last non-white-space byte, searching the whole buffer.
            let mut last = buf.len();
            while last > 0 && is_c_space(buf[last - 1]) {
                last -= 1;
            }
            if last > 0 && buf[last - 1] == b'&' {
                m = last - 1; // the next line overwrites the `&`
                continue;
            }
            if ntriple % 2 == 1 {
                // Keep one byte after the last printable one (LAMMPS: `m += 2` past it).
                m = (last + 1).min(buf.len());
                continue;
            }
            buf.truncate(last);
            origin.truncate(last);
            break;
        }
        // Every cut above is at an ASCII byte, so the buffer is still UTF-8; be defensive anyway.
        let text = String::from_utf8_lossy(&buf).into_owned();
        if text.len() != origin.len() {
            origin.resize(text.len(), (last_line, 1));
        }
        out.push(LogicalLine { text, first_line, last_line, origins: origin });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(s: &str) -> Vec<String> {
        split_logical_lines(s).into_iter().map(|l| l.text).collect()
    }

    #[test]
    fn ampersand_is_raw_concatenation() {
        // docs/lammps-semantics.md, "Reading a line" (verified with lmp): `print "no space&` + `after` -> `no
        // spaceafter`.
        assert_eq!(texts("print \"no space&\nafter\"\n"), ["print \"no spaceafter\""]);
        // `"sp   &` + `    after` keeps both runs of blanks.
        assert_eq!(texts("print   \"sp   &\n    after\"\n"), ["print   \"sp       after\""]);
    }

    #[test]
    fn comment_ending_in_ampersand_swallows_next_line() {
        let l = texts("# comment ending with &\nprint \"SWALLOWED\"\nprint \"visible\"\n");
        assert_eq!(l, ["# comment ending with print \"SWALLOWED\"", "print \"visible\""]);
    }

    #[test]
    fn triple_quotes_keep_one_byte_after_last_printable() {
        // Checked with lmp: the newline is kept when there is no trailing blank ...
        assert_eq!(texts("print \"\"\"triple\nquoted\"\"\"\n"), ["print \"\"\"triple\nquoted\"\"\""]);
        // ... and a trailing blank replaces it (echo was `print """a   b """`).
        assert_eq!(texts("print \"\"\"a   \n  b  \n\"\"\"\n"), ["print \"\"\"a   b \"\"\""]);
    }

    #[test]
    fn trimming_looks_across_the_join() {
        // lmp: `print "x" &` + blank line -> `print "x"`; `a&&` + `&` + `b"` -> `a&b"`.
        assert_eq!(texts("print \"x\" &\n   \n"), ["print \"x\""]);
        assert_eq!(texts("print \"a&&\n&\nb\"\n"), ["print \"a&b\""]);
        assert_eq!(texts("print a&\r\nb\r\n"), ["print ab"]);
    }

    #[test]
    fn end_of_file_keeps_buffer() {
        // lmp echoed `print "x" &` for a last line without newline.
        assert_eq!(texts("print \"x\" &"), ["print \"x\" &"]);
        assert_eq!(texts("print a &\n"), ["print a &\n"]);
        assert_eq!(texts("a\n\nb"), ["a", "", "b"]);
    }

    #[test]
    fn loc_maps_back_to_physical_lines() {
        let l = &split_logical_lines("x\nprint \"ab &\n  cd\" é&\nz\n")[1];
        assert_eq!(l.text, "print \"ab   cd\" éz");
        assert_eq!((l.first_line, l.last_line), (2, 4));
        assert_eq!(l.loc(0), (2, 1));
        assert_eq!(l.loc(7), (2, 8)); // `a`
        assert_eq!(l.loc(10), (3, 1)); // first blank of the next line
        assert_eq!(l.loc(12), (3, 3)); // `c`
        assert_eq!(l.loc(16), (3, 7)); // `é`, column in chars
        assert_eq!(l.loc(17), (3, 7)); // second byte of `é`
        assert_eq!(l.loc(18), (4, 1)); // `z`
        assert_eq!(l.loc(99), (4, 2));
    }
}
