//! Reader of LAMMPS text dumps (`dump custom`/`atom`, plain or gzipped), one snapshot at a time.
//! Mirrors the writer in LAMMPS `src/dump_custom.cpp` / `src/dump.cpp` (format in docs/lammps-semantics.md, "Dump
//! and print files"), so it
//! reads LAMMPS's dumps and ours alike. A snapshot cut off at the end of a file (inside a line, at a line with no
//! newline, or where a gzip stream stops short) is a distinct error ([`DumpError::Truncated`]) so callers can
//! report it and keep the snapshots before it.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

/// Errors of the dump and `fix print` readers; every variant names the file, and the line where there is one.
#[derive(Debug, thiserror::Error)]
pub enum DumpError {
    #[error("{}: cannot read: {source}", file.display())]
    Io { file: PathBuf, source: io::Error },
    #[error("{}:{line}: {message}", file.display())]
    Malformed { file: PathBuf, line: usize, message: String },
    #[error("{}:{line}: {} is cut off at the end of the file ({message})",
            file.display(), step.map_or("a snapshot".to_string(), |s| format!("snapshot of step {s}")))]
    Truncated { file: PathBuf, line: usize, step: Option<i64>, message: String },
}

impl DumpError {
    /// True for a snapshot cut off at the end of a file: report it, skip it, keep the others.
    pub fn is_truncation(&self) -> bool {
        matches!(self, DumpError::Truncated { .. })
    }
}

/// One dump snapshot.
///
/// `data` is stored **per column**: `data[c][i]` is column `columns[c]` of the `i`-th atom row, in file order
/// (LAMMPS writes rows in its local storage order, not by id; docs/lammps-semantics.md, "Storage order and sum
/// order"). Integer columns are kept as `f64`, which is
/// exact for ids below 2^53.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub step: i64,
    /// Boundary letters per axis, `[lo, hi]`: `p`, `f`, `s` or `m` (as written after `BOX BOUNDS`).
    pub boundary: [[char; 2]; 3],
    /// The box bounds as written: for a tilted box its bounding box (LAMMPS's `boxlo_bound`, `boxhi_bound`).
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// A tilted box's `xy xz yz` (`BOX BOUNDS xy xz yz`), `None` for an orthogonal one.
    pub tilt: Option<[f64; 3]>,
    pub columns: Vec<String>,
    pub data: Vec<Vec<f64>>,
    /// Line of its `ITEM: TIMESTEP` in the file (0 when not read from one): the box bounds of axis a are on line
    /// `line + 5 + a`, atom row i on `line + 9 + i`, as LAMMPS writes the header.
    pub line: usize,
}

impl Snapshot {
    pub fn natoms(&self) -> usize {
        self.data.first().map_or(0, |c| c.len())
    }

    /// The file line of atom row `i` (0-based), when the snapshot was read from a file.
    pub fn row_line(&self, i: usize) -> usize {
        self.line + 9 + i
    }

    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The values of one column, by its name in the `ITEM: ATOMS` line.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.column_index(name).map(|i| self.data[i].as_slice())
    }

    /// Like [`Snapshot::column`], with an error that lists the columns that are there.
    pub fn require(&self, name: &str) -> Result<&[f64], String> {
        self.column(name).ok_or_else(|| {
            format!("step {}: no column `{name}` in this dump (columns: {})", self.step, self.columns.join(" "))
        })
    }

    /// True when the axis is periodic (`pp`).
    pub fn periodic(&self, axis: usize) -> bool {
        self.boundary[axis][0] == 'p'
    }

    pub fn box_length(&self) -> [f64; 3] {
        [self.hi[0] - self.lo[0], self.hi[1] - self.lo[1], self.hi[2] - self.lo[2]]
    }

    /// Unwrapped-or-wrapped Cartesian positions, from `x y z`, else `xu yu zu`, else scaled `xs ys zs`
    /// (converted with the box bounds, orthogonal boxes only).
    pub fn positions(&self) -> Result<Vec<[f64; 3]>, String> {
        let n = self.natoms();
        let sets: [([&str; 3], bool); 4] =
            [(["x", "y", "z"], false), (["xu", "yu", "zu"], false), (["xs", "ys", "zs"], true), (["xsu", "ysu", "zsu"], true)];
        for (names, scaled) in sets {
            let cols: Vec<_> = names.iter().filter_map(|c| self.column(c)).collect();
            if cols.len() == 3 {
                let len = self.box_length();
                return Ok((0..n)
                    .map(|i| {
                        let mut p = [cols[0][i], cols[1][i], cols[2][i]];
                        if scaled {
                            for a in 0..3 {
                                p[a] = self.lo[a] + p[a] * len[a];
                            }
                        }
                        p
                    })
                    .collect());
            }
        }
        Err(format!(
            "step {}: no position columns (x y z, xu yu zu or xs ys zs) in this dump (columns: {})",
            self.step,
            self.columns.join(" ")
        ))
    }

    /// Keeps only the atom rows for which `keep(row)` is true.
    pub fn retain_rows(&mut self, keep: impl Fn(usize) -> bool) {
        let mask: Vec<bool> = (0..self.natoms()).map(keep).collect();
        for col in &mut self.data {
            let mut k = 0;
            col.retain(|_| {
                let r = mask[k];
                k += 1;
                r
            });
        }
    }
}

/// Opens a file, transparently gunzipping it when it starts with the gzip magic bytes.
pub fn open_maybe_gz(path: &Path) -> Result<Box<dyn BufRead>, DumpError> {
    let io_err = |source| DumpError::Io { file: path.to_path_buf(), source };
    let mut f = File::open(path).map_err(io_err)?;
    let mut magic = [0u8; 2];
    let n = f.read(&mut magic).map_err(io_err)?;
    let f = File::open(path).map_err(io_err)?;
    if n == 2 && magic == [0x1f, 0x8b] {
        Ok(Box::new(BufReader::new(flate2::read::MultiGzDecoder::new(f))))
    } else {
        Ok(Box::new(BufReader::new(f)))
    }
}

/// Streaming reader: an iterator of snapshots. After a malformed snapshot it stops (the position in the file
/// is no longer trustworthy); a truncation is by definition the last item.
pub struct DumpReader {
    file: PathBuf,
    input: Box<dyn BufRead>,
    line_no: usize,
    buf: String,
    /// A line read ahead (to tell a cut-off last line from a bad one in the middle).
    peeked: Option<(usize, String)>,
    done: bool,
    /// The gzip stream ended before its end marker (a run killed while writing): the data read so far is good,
    /// the file is treated as ending there, and the snapshot it cuts is reported as truncated.
    gz_cut: bool,
    /// The last line read had no end-of-line: the file ends inside it.
    unterminated: bool,
}

/// Outcome of reading one line: `None` at the end of the file.
type Line = Option<(usize, String)>;

impl DumpReader {
    pub fn open(path: impl AsRef<Path>) -> Result<Self, DumpError> {
        let path = path.as_ref();
        Ok(Self::from_reader(path, open_maybe_gz(path)?))
    }

    /// Reads from any buffered input; `name` is used in messages.
    pub fn from_reader(name: impl AsRef<Path>, input: Box<dyn BufRead>) -> Self {
        DumpReader {
            file: name.as_ref().to_path_buf(),
            input,
            line_no: 0,
            buf: String::new(),
            peeked: None,
            done: false,
            gz_cut: false,
            unterminated: false,
        }
    }

    fn next_line(&mut self) -> Result<Line, DumpError> {
        if let Some(p) = self.peeked.take() {
            return Ok(Some(p));
        }
        if self.gz_cut {
            return Ok(None);
        }
        self.buf.clear();
        let n = match self.input.read_line(&mut self.buf) {
            Ok(n) => n,
            // flate2's word for a stream cut short; what was decoded before it (maybe half a line) is kept.
            Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => {
                self.gz_cut = true;
                self.buf.len()
            }
            Err(source) => {
                return Err(DumpError::Io { file: self.file.clone(), source });
            }
        };
        if n == 0 {
            return Ok(None);
        }
        self.line_no += 1;
        self.unterminated = !self.buf.ends_with('\n');
        let s = self.buf.trim_end_matches(['\n', '\r']).to_string();
        Ok(Some((self.line_no, s)))
    }

    fn at_eof(&mut self) -> Result<bool, DumpError> {
        if self.peeked.is_some() {
            return Ok(false);
        }
        self.peeked = self.next_line()?;
        Ok(self.peeked.is_none())
    }

    fn malformed(&self, line: usize, message: impl Into<String>) -> DumpError {
        DumpError::Malformed { file: self.file.clone(), line, message: message.into() }
    }

    fn truncated(&self, step: Option<i64>, message: impl Into<String>) -> DumpError {
        let mut message = message.into();
        if self.gz_cut {
            message += "; the gzip stream is incomplete";
        }
        DumpError::Truncated { file: self.file.clone(), line: self.line_no, step, message }
    }

    /// Next line, which must exist (else the snapshot is truncated).
    fn expect_line(&mut self, step: Option<i64>, what: &str) -> Result<(usize, String), DumpError> {
        match self.next_line()? {
            Some(l) => Ok(l),
            None => Err(self.truncated(step, format!("the file ends where {what} was expected"))),
        }
    }

    /// A value line of the header; a last line cut in the middle is a truncation.
    fn parse_header_value<T: std::str::FromStr>(
        &mut self,
        step: Option<i64>,
        what: &str,
    ) -> Result<T, DumpError> {
        let (ln, l) = self.expect_line(step, what)?;
        match l.trim().parse::<T>() {
            Ok(v) => Ok(v),
            Err(_) if self.at_eof()? => Err(self.truncated(step, format!("incomplete {what} `{l}`"))),
            Err(_) => Err(self.malformed(ln, format!("expected {what}, found `{l}`"))),
        }
    }

    fn read_snapshot(&mut self) -> Result<Option<Snapshot>, DumpError> {
        // Skip blank lines between snapshots; optional `ITEM: UNITS` / `ITEM: TIME` (dump_modify units/time).
        let (ln, first) = loop {
            match self.next_line()? {
                // A gzip stream cut right after a complete snapshot may still have lost whole snapshots.
                None if self.gz_cut => return Err(self.truncated(None, format!("nothing after line {}", self.line_no))),
                None => return Ok(None),
                Some((_, l)) if l.trim().is_empty() => continue,
                Some((ln, l)) if l.trim() == "ITEM: UNITS" || l.trim() == "ITEM: TIME" => {
                    if self.next_line()?.is_none() {
                        return Err(self.truncated(None, format!("the file ends after `{l}` (line {ln})")));
                    }
                }
                Some(l) => break l,
            }
        };
        let ln_timestep = ln;
        if first.trim() != "ITEM: TIMESTEP" {
            if self.at_eof()? && "ITEM: TIMESTEP".starts_with(first.trim()) {
                return Err(self.truncated(None, format!("incomplete line `{first}`")));
            }
            return Err(self.malformed(ln, format!("expected `ITEM: TIMESTEP`, found `{first}`")));
        }
        let step: i64 = self.parse_header_value(None, "the timestep")?;
        let st = Some(step);
        self.expect_item(st, "ITEM: NUMBER OF ATOMS")?;
        let n: usize = self.parse_header_value(st, "the number of atoms")?;

        let (ln, l) = self.expect_line(st, "`ITEM: BOX BOUNDS`")?;
        let Some(rest) = l.strip_prefix("ITEM: BOX BOUNDS") else {
            return Err(self.header_error(ln, &l, st, "ITEM: BOX BOUNDS")?);
        };
        let mut words: Vec<&str> = rest.split_whitespace().collect();
        // A tilted box: `xy xz yz` before the boundary letters, a third number (the tilt) on each bounds line.
        let tilted = words.len() >= 3 && words[..3] == ["xy", "xz", "yz"];
        if tilted {
            words.drain(..3);
        }
        let mut tilt = [0.0; 3];
        let mut boundary = [['f'; 2]; 3];
        if !words.is_empty() {
            if words.len() != 3 || !words.iter().all(|w| w.len() == 2 && w.chars().all(|c| "pfsm".contains(c))) {
                if self.at_eof()? {
                    return Err(self.truncated(st, format!("incomplete line `{l}`")));
                }
                return Err(self.malformed(ln, format!("expected three boundary pairs of p/f/s/m like `pp pp fm`, found `{}`", rest.trim())));
            }
            for (a, w) in words.iter().enumerate() {
                let mut c = w.chars();
                boundary[a] = [c.next().unwrap_or('f'), c.next().unwrap_or('f')];
            }
        }
        let mut lo = [0.0; 3];
        let mut hi = [0.0; 3];
        for a in 0..3 {
            let (ln, l) = self.expect_line(st, "box bounds")?;
            let v: Vec<f64> = l.split_whitespace().map_while(|w| w.parse().ok()).collect();
            let want = if tilted { 3 } else { 2 };
            if v.len() < want || l.split_whitespace().count() != want {
                if self.at_eof()? {
                    return Err(self.truncated(st, format!("incomplete box bounds `{l}`")));
                }
                return Err(self.malformed(ln, format!("expected `lo hi` box bounds of axis {}, found `{l}`", ["x", "y", "z"][a])));
            }
            lo[a] = v[0];
            hi[a] = v[1];
            if tilted {
                tilt[a] = v[2];
            }
        }
        let (ln, l) = self.expect_line(st, "`ITEM: ATOMS`")?;
        let Some(rest) = l.strip_prefix("ITEM: ATOMS") else {
            return Err(self.header_error(ln, &l, st, "ITEM: ATOMS")?);
        };
        let columns: Vec<String> = rest.split_whitespace().map(String::from).collect();
        if columns.is_empty() {
            return Err(self.malformed(ln, "`ITEM: ATOMS` lists no columns"));
        }
        let nc = columns.len();
        // The count is the file's word: values are reserved up to a bound (8 MB over all columns) and then grow as
        // they are read, so a header announcing 10^12 atoms (or 2e9 atoms of 4000 columns) fails as a truncated
        // snapshot where the rows stop, not as an abort here.
        const RESERVED_VALUES: usize = 1 << 20;
        let mut data: Vec<Vec<f64>> = (0..nc).map(|_| Vec::with_capacity(n.min(RESERVED_VALUES / nc))).collect();
        for i in 0..n {
            let (ln, l) = self.expect_line(st, &format!("atom row {} of {n}", i + 1))?;
            let mut k = 0;
            let mut bad: Option<&str> = None;
            for w in l.split_whitespace() {
                if k == nc {
                    k += 1;
                    break;
                }
                match w.parse::<f64>() {
                    Ok(v) => data[k].push(v),
                    Err(_) => {
                        bad = Some(w);
                        break;
                    }
                }
                k += 1;
            }
            // LAMMPS ends every line with a newline: a last row without one may have lost digits, even if
            // its numbers parse ("0.5" cut to "0.").
            let cut_in_row = self.unterminated && self.at_eof()?;
            if cut_in_row && k == nc && bad.is_none() {
                return Err(self.truncated(st, format!("atom row {} of {n} has no end of line: `{l}`", i + 1)));
            }
            if k != nc || bad.is_some() {
                if self.at_eof()? {
                    return Err(self.truncated(st, format!("atom row {} of {n} is incomplete: `{l}`", i + 1)));
                }
                let msg = match bad {
                    Some(w) => format!("atom row {} of {n}: `{w}` is not a number", i + 1),
                    None => format!(
                        "atom row {} of {n} has {} values, the ATOMS line has {nc} columns ({})",
                        i + 1,
                        l.split_whitespace().count(),
                        columns.join(" ")
                    ),
                };
                return Err(self.malformed(ln, msg));
            }
        }
        Ok(Some(Snapshot { step, boundary, lo, hi, tilt: tilted.then_some(tilt), columns, data, line: ln_timestep }))
    }

    fn expect_item(&mut self, step: Option<i64>, item: &str) -> Result<(), DumpError> {
        let (ln, l) = self.expect_line(step, &format!("`{item}`"))?;
        if l.trim() == item {
            return Ok(());
        }
        Err(self.header_error(ln, &l, step, item)?)
    }

    /// The error for a header line that is not the expected item: truncated if it is a cut-off last line.
    fn header_error(&mut self, ln: usize, l: &str, step: Option<i64>, item: &str) -> Result<DumpError, DumpError> {
        if self.at_eof()? && item.starts_with(l.trim()) {
            return Ok(self.truncated(step, format!("incomplete line `{l}`")));
        }
        Ok(self.malformed(ln, format!("expected `{item}`, found `{l}`")))
    }
}

impl Iterator for DumpReader {
    type Item = Result<Snapshot, DumpError>;
    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.read_snapshot() {
            Ok(Some(s)) => Some(Ok(s)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// A `fix print` output file: `#` header lines (one per creation of the fix, so `append` repeats it), then rows
/// of whitespace-separated numbers (docs/lammps-semantics.md, "Dump and print files").
#[derive(Debug, Clone, PartialEq)]
pub struct PrintTable {
    /// The header lines, in order, without the leading `#`.
    pub headers: Vec<String>,
    /// Numeric rows.
    pub rows: Vec<Vec<f64>>,
    /// For each row, the index of the header (segment) it follows: an appended file holds several runs.
    pub segment: Vec<usize>,
    /// For each row, its line in the file.
    pub lines: Vec<usize>,
}

impl PrintTable {
    pub fn read(path: impl AsRef<Path>) -> Result<Self, DumpError> {
        let path = path.as_ref();
        let input = open_maybe_gz(path)?;
        Self::from_reader(path, input)
    }

    pub fn from_reader(name: &Path, input: impl BufRead) -> Result<Self, DumpError> {
        let mut t = PrintTable { headers: vec![], rows: vec![], segment: vec![], lines: vec![] };
        let mut ncols: Option<usize> = None;
        for (i, line) in input.lines().enumerate() {
            let ln = i + 1;
            let line = line.map_err(|source| DumpError::Io { file: name.to_path_buf(), source })?;
            let s = line.trim();
            if s.is_empty() {
                continue;
            }
            if let Some(h) = s.strip_prefix('#') {
                t.headers.push(h.trim().to_string());
                continue;
            }
            let mut row = Vec::new();
            for w in s.split_whitespace() {
                match w.parse::<f64>() {
                    Ok(v) => row.push(v),
                    Err(_) => {
                        return Err(DumpError::Malformed {
                            file: name.to_path_buf(),
                            line: ln,
                            message: format!("`{w}` is not a number (fix print rows must be numbers)"),
                        })
                    }
                }
            }
            match ncols {
                None => ncols = Some(row.len()),
                Some(nc) if nc != row.len() => {
                    return Err(DumpError::Malformed {
                        file: name.to_path_buf(),
                        line: ln,
                        message: format!("{} values on this row, {nc} on the first row", row.len()),
                    })
                }
                _ => {}
            }
            t.rows.push(row);
            t.segment.push(t.headers.len().saturating_sub(1));
            t.lines.push(ln);
        }
        Ok(t)
    }

    /// Column `c` of all rows.
    pub fn column(&self, c: usize) -> Vec<f64> {
        self.rows.iter().map(|r| r.get(c).copied().unwrap_or(f64::NAN)).collect()
    }

    /// Drops a row that repeats the first-column value of the row just before it in the same segment:
    /// LAMMPS prints the boundary step between two runs twice (end of one, setup of the next;
    /// docs/lammps-semantics.md, "Runs, setup and fix move").
    pub fn dedup_run_boundaries(&mut self) {
        let mut keep = vec![true; self.rows.len()];
        for i in 1..self.rows.len() {
            if self.segment[i] == self.segment[i - 1] && self.rows[i].first() == self.rows[i - 1].first() {
                keep[i] = false;
            }
        }
        let mut it = keep.iter();
        self.rows.retain(|_| *it.next().unwrap_or(&true));
        let mut it = keep.iter();
        self.segment.retain(|_| *it.next().unwrap_or(&true));
        let mut it = keep.iter();
        self.lines.retain(|_| *it.next().unwrap_or(&true));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_str(s: &str) -> Vec<Result<Snapshot, DumpError>> {
        DumpReader::from_reader("t.dump", Box::new(io::Cursor::new(s.as_bytes().to_vec()))).collect()
    }

    const SNAP: &str = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp fm\n\
-5.9999999999999998e-02 5.9999999999999998e-02\n0 1\n0 2\nITEM: ATOMS id type x y z radius\n\
2 1 0.1 0.2 0.3 0.5\n1 1 -8.45006e-18 0.00522475 1 0.5\n";

    #[test]
    fn reads_lammps_snapshot() {
        let v = read_str(&format!("{SNAP}{}", SNAP.replace("\n100\n", "\n200\n")));
        assert_eq!(v.len(), 2);
        let s = v[0].as_ref().unwrap();
        assert_eq!(s.step, 100);
        assert_eq!(s.boundary, [['p', 'p'], ['p', 'p'], ['f', 'm']]);
        assert_eq!(s.lo[0], -0.06);
        assert_eq!(s.column("id").unwrap(), &[2.0, 1.0]);
        assert_eq!(s.column("y").unwrap()[1], 0.00522475);
        assert!(s.periodic(0) && !s.periodic(2));
        assert_eq!(v[1].as_ref().unwrap().step, 200);
    }

    #[test]
    fn cut_off_last_row_is_truncation_with_line() {
        let text = format!("{SNAP}{}", &SNAP.replace("\n100\n", "\n200\n")[..SNAP.len() - 8]);
        let v = read_str(&text);
        assert!(v[0].is_ok());
        let e = v[1].as_ref().unwrap_err();
        assert!(e.is_truncation(), "{e}");
        assert_eq!(e.to_string(), "t.dump:22: snapshot of step 200 is cut off at the end of the file (atom row 2 of 2 is incomplete: `1 1 -8.45006e-18 0.0052247`)");
    }

    #[test]
    fn missing_rows_is_truncation() {
        let text = SNAP.lines().take(10).collect::<Vec<_>>().join("\n") + "\n";
        let e = read_str(&text).pop().unwrap().unwrap_err();
        assert!(e.is_truncation());
        assert!(e.to_string().starts_with("t.dump:10: snapshot of step 100 is cut off"), "{e}");
    }

    #[test]
    fn last_row_without_end_of_line_is_truncation() {
        // "0.5" cut to "0.": every value parses, but the line has no newline, which LAMMPS always writes.
        let text = format!("{SNAP}{}", &SNAP.replace("\n100\n", "\n200\n")[..SNAP.len() - 2]);
        let v = read_str(&text);
        assert!(v[0].is_ok());
        let e = v[1].as_ref().unwrap_err();
        assert!(e.is_truncation(), "{e}");
        assert_eq!(e.to_string(), "t.dump:22: snapshot of step 200 is cut off at the end of the file (atom row 2 of 2 has no end of line: `1 1 -8.45006e-18 0.00522475 1 0.`)");
        // The same file with its last newline is two complete snapshots.
        assert!(read_str(&format!("{SNAP}{}", SNAP.replace("\n100\n", "\n200\n"))).iter().all(|s| s.is_ok()));
    }

    #[test]
    fn cut_gzip_stream_keeps_the_complete_snapshots() {
        // A gzip file cut short (a run killed while writing it): flate2 reports UnexpectedEof. The snapshots
        // decoded before the cut are kept, the one in progress is a truncation that says the stream is incomplete.
        use std::io::Write;
        let mut plain = String::new();
        for step in 0..40 {
            plain += &SNAP.replace("\n100\n", &format!("\n{step}\n"));
        }
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        e.write_all(plain.as_bytes()).unwrap();
        let gz = e.finish().unwrap();
        let cut = gz[..gz.len() * 2 / 3].to_vec();
        let input = Box::new(io::BufReader::new(flate2::read::MultiGzDecoder::new(io::Cursor::new(cut))));
        let v: Vec<_> = DumpReader::from_reader("t.dump.gz", input).collect();
        let (last, good) = v.split_last().unwrap();
        assert!(good.len() >= 5 && good.iter().all(|s| s.is_ok()), "{} snapshots before the cut", good.len());
        for (k, s) in good.iter().enumerate() {
            assert_eq!(s.as_ref().unwrap().step, k as i64);
        }
        let e = last.as_ref().unwrap_err();
        assert!(e.is_truncation() && e.to_string().ends_with("; the gzip stream is incomplete)"), "{e}");
        // The whole stream reads as 40 snapshots.
        let input = Box::new(io::BufReader::new(flate2::read::MultiGzDecoder::new(io::Cursor::new(gz))));
        assert_eq!(DumpReader::from_reader("t.dump.gz", input).filter(|s| s.is_ok()).count(), 40);
    }

    #[test]
    fn bad_number_in_the_middle_is_malformed() {
        let text = format!("{}{SNAP}", SNAP.replace("0.2 0.3", "0.2 abc"));
        let e = read_str(&text).pop().unwrap().unwrap_err();
        assert!(!e.is_truncation());
        assert_eq!(e.to_string(), "t.dump:10: atom row 1 of 2: `abc` is not a number");
    }

    #[test]
    fn fix_print_append_segments_and_duplicates() {
        let text = "# Fix print output for fix result\n0 1.5\n0.1 2\n0.1 2\n# Fix print output for fix result\n0 3\n";
        let mut t = PrintTable::from_reader(Path::new("ke.txt"), io::Cursor::new(text)).unwrap();
        assert_eq!(t.rows.len(), 4);
        t.dedup_run_boundaries();
        assert_eq!(t.column(0), vec![0.0, 0.1, 0.0]);
        assert_eq!(t.segment, vec![0, 0, 1]);
        assert_eq!(t.lines, vec![2, 3, 6]);
        let e = PrintTable::from_reader(Path::new("ke.txt"), io::Cursor::new("# h\n1 2\n1 x\n")).unwrap_err();
        assert_eq!(e.to_string(), "ke.txt:3: `x` is not a number (fix print rows must be numbers)");
    }
}
