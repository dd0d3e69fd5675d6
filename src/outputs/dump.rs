//! `dump custom`, `atom`, `xyz` and `local` text snapshots (`src/dump_custom.cpp`, `dump_atom.cpp`, `dump_xyz.cpp`,
//! `dump_local.cpp`, `src/dump.cpp`): `*` per-step files, `.gz` files, `%d`/`%g` defaults, the `dump_modify`
//! settings (`format`, `sort`, `thresh`, `header`, `units`, `time`, `delay`, `append`), box bounds `%-1.16e`.

use crate::engine::comparison::Comparison;
use crate::engine::atoms::Atoms;
use std::fs::File;
use std::io::{BufWriter, Write};

use crate::engine::system::System;
use crate::formats::cfmt;

/// Per-atom columns of `dump custom`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Id,
    Type,
    X(usize),
    /// `xs ys zs`: the fraction of the box (`Domain::x2lamda`), as `dump atom` writes by default.
    Xs(usize),
    Xu(usize),
    /// `xsu ysu zsu`: the box fraction plus the image count, added as `DumpCustom::pack_xsu` adds it (through the
    /// image word's biased value, so the last bits are LAMMPS's).
    Xsu(usize),
    Image(usize),
    /// `proc` and `procp1`: the writing process, 0 or 1 on one process.
    Proc(i64),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
    Radius,
    Diameter,
    Mass,
    /// `element`: the type's name from `dump_modify element` (`C` for every type until set).
    Element,
    /// A column the interpreter evaluates (`c_ID`, `c_ID[N]`, `v_name`): the k-th of `DumpCustom::extra`.
    Extra(usize),
    /// `dump local`'s `index`: the row's number, from 1.
    Index,
}

/// LAMMPS's image-count bias (`IMGMAX`, `1 << (IMGBITS - 1)` with the default 10 bits per dimension).
const IMGMAX: i64 = 512;

impl Field {
    pub fn parse(word: &str) -> Option<Field> {
        Some(match word {
            "id" => Field::Id,
            "type" => Field::Type,
            "x" => Field::X(0),
            "y" => Field::X(1),
            "z" => Field::X(2),
            "xs" => Field::Xs(0),
            "ys" => Field::Xs(1),
            "zs" => Field::Xs(2),
            "xu" => Field::Xu(0),
            "yu" => Field::Xu(1),
            "zu" => Field::Xu(2),
            "xsu" => Field::Xsu(0),
            "ysu" => Field::Xsu(1),
            "zsu" => Field::Xsu(2),
            "proc" => Field::Proc(0),
            "procp1" => Field::Proc(1),
            "ix" => Field::Image(0),
            "iy" => Field::Image(1),
            "iz" => Field::Image(2),
            "vx" => Field::V(0),
            "vy" => Field::V(1),
            "vz" => Field::V(2),
            "fx" => Field::F(0),
            "fy" => Field::F(1),
            "fz" => Field::F(2),
            "omegax" => Field::Omega(0),
            "omegay" => Field::Omega(1),
            "omegaz" => Field::Omega(2),
            "tqx" => Field::Torque(0),
            "tqy" => Field::Torque(1),
            "tqz" => Field::Torque(2),
            "radius" => Field::Radius,
            "diameter" => Field::Diameter,
            "mass" => Field::Mass,
            "element" => Field::Element,
            _ => return None,
        })
    }

    pub const NAMES: &'static [&'static str] = &[
        "id", "type", "proc", "procp1", "x", "y", "z", "xs", "ys", "zs", "xu", "yu", "zu", "xsu", "ysu", "zsu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz", "tqx", "tqy",
        "tqz", "radius", "diameter", "mass", "element",
    ];

    pub fn is_int(self) -> bool {
        matches!(self, Field::Id | Field::Type | Field::Image(_) | Field::Proc(_) | Field::Index)
    }
}

enum Value {
    Int(i64),
    Float(f64),
}

impl Value {
    /// The value as LAMMPS packs it into its dump buffer of doubles (what `sort N` and `thresh` compare).
    fn number(&self) -> f64 {
        match *self {
            Value::Int(v) => v as f64,
            Value::Float(v) => v,
        }
    }
}

/// The dump styles sablier writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    Custom,
    /// `dump atom`: `id type xs ys zs`, or `x y z` under `scale no`, then `ix iy iz` under `image yes`.
    Atom,
    /// `dump xyz`: the XYZ format, the type (or its `element` name) and `x y z`, sorted by ID by default.
    Xyz,
    Local,
}

impl Style {
    pub fn name(self) -> &'static str {
        match self {
            Style::Custom => "custom",
            Style::Atom => "atom",
            Style::Xyz => "xyz",
            Style::Local => "local",
        }
    }
}

/// `dump_modify sort`: off, by atom ID, or by the value of column `col` (from 0) of the style's packed values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sort {
    Off,
    Id,
    Column { col: usize, descending: bool },
}

/// Whether an atom with value `v` stays, against `r`: the negation of the test by which `DumpCustom::count`
/// un-chooses one, so a NaN stays or goes as it does there (not `Comparison::holds`, false for a NaN).
fn keeps(op: Comparison, v: f64, r: f64) -> bool {
    !match op {
        Comparison::Lt => v >= r,
        Comparison::Le => v > r,
        Comparison::Gt => v <= r,
        Comparison::Ge => v < r,
        Comparison::Eq => v != r,
        Comparison::Ne => v == r,
        Comparison::Xor => (v == 0.0 && r == 0.0) || (v != 0.0 && r != 0.0),
    }
}

/// What a threshold compares with: a number, or `LAST`, each atom's value at the previous snapshot. LAMMPS keeps
/// those in a fix STORE that moves with the atoms; here they are kept by atom ID, the same thing on one process.
#[derive(Clone, Debug)]
pub enum Reference {
    Value(f64),
    Last { values: std::collections::HashMap<i64, f64>, first: bool },
}

/// One `dump_modify thresh attribute operator value`.
#[derive(Clone, Debug)]
pub struct Thresh {
    pub field: Field,
    pub word: String,
    pub op: Comparison,
    pub reference: Reference,
}

/// An open single-file dump: plain text, or piped through gzip as LAMMPS's `gzip -6 > file` (the bytes inside
/// are the same; the compressed framing is not, so compare gzipped dumps after decompressing).
enum Sink {
    Plain(BufWriter<File>),
    Gzip(flate2::write::GzEncoder<BufWriter<File>>),
}

impl Sink {
    fn out(&mut self) -> &mut dyn Write {
        match self {
            Sink::Plain(w) => w,
            Sink::Gzip(w) => w,
        }
    }
}

pub struct DumpCustom {
    pub id: String,
    pub group: String,
    pub style: Style,
    pub every: i64,
    /// `dump_modify every v_name`: the next step to write is the variable's value, evaluated at each run's setup
    /// and after each snapshot (`Output::setup`, `Output::write`).
    pub every_var: Option<String>,
    pub next_var: Option<i64>,
    pub file: String,
    pub fields: Vec<Field>,
    pub columns: String,
    /// `dump_modify format line`, as given (`dump atom` and `xyz` use it as one printf template).
    pub format_line: Option<String>,
    pub format_float: Option<String>,
    pub format_int: Option<String>,
    pub format_column: Vec<Option<String>>,
    /// The words of the `Field::Extra` columns, in order, then those only a threshold reads.
    pub extra: Vec<String>,
    pub sort: Sort,
    pub first: bool,
    pub pad: usize,
    /// `dump atom`'s `scale` and `image`.
    pub scale: bool,
    pub image: bool,
    /// `dump_modify element`: a name per type (from type 1).
    pub typenames: Option<Vec<String>>,
    pub thresh: Vec<Thresh>,
    /// `dump_modify region ID`: only atoms inside the region (`DumpCustom::count`, before the thresholds).
    pub region: Option<String>,
    /// `dump_modify header no` writes no header; `units yes` writes `ITEM: UNITS` once per file, `time yes`
    /// `ITEM: TIME` in every header; `delay N` writes nothing before step N; `append yes` opens at the end.
    pub header: bool,
    pub units: bool,
    pub time: bool,
    pub delay: Option<i64>,
    pub append: bool,
    /// Last step written, so a run boundary never duplicates a snapshot.
    pub last_written: Option<i64>,
    /// `dump local`: rows of local computes (`Field::Extra` columns hold them, one value per row) instead of atoms.
    pub local: bool,
    /// `dump local`'s word for its rows (`dump_modify label`): `ITEM: NUMBER OF ENTRIES`, `ITEM: ENTRIES ...`.
    pub label: String,
    /// `dump_modify pbc yes`: positions written wrapped into the periodic box, on a copy (`Dump::write`).
    pub pbc: bool,
    /// Whether the name had a `%` (LAMMPS's `multiproc`): one file per processor cluster, so `fileper` and
    /// `nfile` apply. Serially that is one file, the `%` replaced by 0.
    pub multiproc: bool,
    /// `dump_modify maxfiles N` of a per-step dump: only the last N files are kept (`Dump::openfile`).
    pub maxfiles: Option<usize>,
    /// The files kept under `maxfiles`, oldest at `fileidx` once the ring is full.
    kept: Vec<String>,
    fileidx: usize,
    /// `dump_modify refresh c_ID`: the compute told after each snapshot (checked to exist at each write).
    pub refresh: Option<String>,
    out: Option<Sink>,
    /// Whether the open file has its `ITEM: UNITS` (LAMMPS's `unit_count`, reset at each open).
    units_written: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum DumpError {
    #[error("Cannot open dump file {0}: {1}")]
    Open(String, String),
    #[error("Dump_modify format line is too short")]
    FormatShort,
    #[error("{0}")]
    Format(String),
    #[error("Error writing dump file {0}: {1}")]
    Write(String, String),
}

impl DumpCustom {
    pub fn new(id: String, group: String, every: i64, file: String, fields: Vec<Field>, columns: String) -> DumpCustom {
        let n = fields.len();
        DumpCustom {
            id,
            group,
            style: Style::Custom,
            every,
            every_var: None,
            next_var: None,
            file,
            fields,
            columns,
            format_line: None,
            format_float: None,
            format_int: None,
            format_column: vec![None; n],
            extra: Vec::new(),
            sort: Sort::Off,
            first: false,
            pad: 0,
            scale: true,
            image: false,
            typenames: None,
            thresh: Vec::new(),
            region: None,
            header: true,
            units: false,
            time: false,
            delay: None,
            append: false,
            last_written: None,
            local: false,
            label: "ENTRIES".to_string(),
            pbc: false,
            multiproc: false,
            maxfiles: None,
            kept: Vec::new(),
            fileidx: 0,
            refresh: None,
            out: None,
            units_written: false,
        }
    }

    /// `dump ID group atom N file`: its columns follow `scale` and `image` (`DumpAtom::init_style`).
    pub fn new_atom(id: String, group: String, every: i64, file: String) -> DumpCustom {
        let mut d = DumpCustom::new(id, group, every, file, Vec::new(), String::new());
        d.style = Style::Atom;
        d.atom_columns();
        d
    }

    /// `dump ID group xyz N file` (`DumpXYZ`): sorted by ID unless told otherwise.
    pub fn new_xyz(id: String, group: String, every: i64, file: String) -> DumpCustom {
        let fields = vec![Field::Type, Field::X(0), Field::X(1), Field::X(2)];
        let mut d = DumpCustom::new(id, group, every, file, fields, String::new());
        d.style = Style::Xyz;
        d.sort = Sort::Id;
        d
    }

    /// `dump atom`'s columns for its current `scale` and `image`.
    pub fn atom_columns(&mut self) {
        let mut fields = vec![Field::Id, Field::Type];
        let (pos, names): (fn(usize) -> Field, &str) = if self.scale { (Field::Xs, "id type xs ys zs") } else { (Field::X, "id type x y z") };
        fields.extend((0..3).map(pos));
        let mut columns = names.to_string();
        if self.image {
            fields.extend((0..3).map(Field::Image));
            columns.push_str(" ix iy iz");
        }
        self.format_column = vec![None; fields.len()];
        self.fields = fields;
        self.columns = columns;
    }

    /// The values LAMMPS packs per atom, in order (`size_one` of them): what `sort N` numbers from 1.
    fn packed(&self) -> Vec<Field> {
        match self.style {
            Style::Xyz => vec![Field::Id, Field::Type, Field::X(0), Field::X(1), Field::X(2)],
            _ => self.fields.clone(),
        }
    }

    /// The number of packed values: `sort N` beyond it is LAMMPS's "Dump sort column is invalid".
    pub fn size_one(&self) -> usize {
        self.packed().len()
    }

    fn per_step(&self) -> bool {
        self.file.contains('*')
    }

    fn compressed(&self) -> bool {
        self.file.ends_with(".gz")
    }

    fn file_for(&self, step: i64) -> String {
        if self.per_step() {
            let s = if self.pad > 0 { format!("{:0width$}", step, width = self.pad) } else { step.to_string() };
            self.file.replacen('*', &s, 1)
        } else {
            self.file.clone()
        }
    }

    /// Whether this step is due (at a run's `setup` or at the end of a step); never twice for the same step. At a
    /// setup, a dump with `dump_modify first yes` that has written nothing yet is due off its period too
    /// (LAMMPS's `Output::setup`: `last_dump < 0 && first_flag`). A dump timed by a variable is due at the step
    /// the variable last gave.
    pub fn due(&self, step: i64, setup: bool) -> bool {
        let periodic = match self.every_var {
            Some(_) => !setup && self.next_var == Some(step),
            None => self.every > 0 && step % self.every == 0,
        };
        (periodic && self.last_written != Some(step)) || (setup && self.first && self.last_written.is_none())
    }

    /// Run init: a single-file dump opens its file at the first run (truncated, or at its end under `append yes`).
    pub fn init(&mut self) -> Result<(), DumpError> {
        if !self.per_step() && self.out.is_none() {
            let f = crate::outputs::open_text(std::path::Path::new(&self.file), self.append)
                .map_err(|e| DumpError::Open(self.file.clone(), crate::interpreter::error::io_reason(&e)))?;
            let w = BufWriter::new(f);
            self.out = Some(if self.compressed() { Sink::Gzip(flate2::write::GzEncoder::new(w, flate2::Compression::new(6))) } else { Sink::Plain(w) });
            self.units_written = false;
        }
        Ok(())
    }

    fn formats(&self) -> Result<Vec<String>, DumpError> {
        let defaults: Vec<String> = match &self.format_line {
            Some(line) => {
                let words: Vec<String> = line.split_whitespace().map(|s| s.to_string()).collect();
                if words.len() < self.fields.len() {
                    return Err(DumpError::FormatShort);
                }
                words
            }
            None => self.fields.iter().map(|f| if f.is_int() { "%d".to_string() } else { "%g".to_string() }).collect(),
        };
        Ok(self
            .fields
            .iter()
            .enumerate()
            .map(|(i, f)| {
                if let Some(c) = &self.format_column[i] {
                    c.clone()
                } else if f.is_int() && self.format_int.is_some() {
                    self.format_int.clone().unwrap_or_default()
                } else if !f.is_int() && self.format_float.is_some() {
                    self.format_float.clone().unwrap_or_default()
                } else {
                    defaults[i].clone()
                }
            })
            .collect())
    }

    /// Writes one snapshot of the atoms in `groupbit`; `extra[k]` holds the per-atom values of `Field::Extra(k)`.
    /// Per-step files are written to a temporary name and renamed, so a crash never leaves a torn snapshot that
    /// looks whole. Before a `delay` step nothing is written, but the step counts as dumped (`Dump::write` returns
    /// early; `Output` records it).
    /// `inside` is, with `dump_modify region`, whether each atom is in the region.
    pub fn write(&mut self, sys: &System, groupbit: u32, extra: &[Vec<f64>], inside: Option<&[bool]>) -> Result<(), DumpError> {
        let step = sys.step;
        if self.delay.is_some_and(|d| step < d) {
            self.last_written = Some(step);
            return Ok(());
        }
        if self.per_step() {
            self.units_written = false;
        }
        // `pbc yes` wraps a copy of the atoms after they are chosen (thresholds and regions see them as they are)
        // and before they are packed, as `Dump::write` does; a tilted box wraps in fractional coordinates.
        let wrapped = (self.pbc && self.style != Style::Local).then(|| {
            let mut a = sys.atoms.clone();
            if sys.domain.triclinic {
                sys.domain.to_lamda(&mut a);
                sys.domain.pbc_lamda(&mut a);
                sys.domain.from_lamda(&mut a);
            } else {
                sys.domain.pbc(&mut a);
            }
            a
        });
        let view = wrapped.as_ref().unwrap_or(&sys.atoms);
        let buf = match self.style {
            Style::Local => {
                let convs = self.convs()?;
                self.local_text(sys, extra, &convs)?
            }
            Style::Custom => {
                let convs = self.convs()?;
                self.atoms_text(sys, view, groupbit, extra, inside, &convs)?
            }
            Style::Atom | Style::Xyz => self.template_text(sys, view, groupbit, extra, None)?,
        };
        self.emit(step, &buf)
    }

    /// Each column's conversion parsed once per write (it was parsed, and its text allocated, per value: a %.17g
    /// dump of the full box took 45 ms against lmp's 11).
    fn convs(&self) -> Result<Vec<cfmt::Conv>, DumpError> {
        self.formats()?
            .iter()
            .zip(&self.fields)
            .map(|(f, field)| match field {
                // The element name is written as text; its conversion is never used.
                Field::Element => cfmt::Conv::float("%g"),
                _ if field.is_int() => cfmt::Conv::int(f),
                _ => cfmt::Conv::float(f),
            })
            .collect::<Result<_, _>>()
            .map_err(|e| DumpError::Format(e.to_string()))
    }

    /// The header every snapshot starts with, up to and with the box bounds; `what` is `ATOMS` or `ENTRIES`.
    /// `ITEM: UNITS` comes once per file, `ITEM: TIME` (`Dump::compute_time`, `%.16g`) in each.
    fn header(&mut self, buf: &mut String, sys: &System, what: &str, n: usize) -> Result<(), DumpError> {
        let fmt = |spec: &str, v: f64| cfmt::format_f64(spec, v).map_err(|e| DumpError::Format(e.to_string()));
        if self.units && !self.units_written {
            self.units_written = true;
            buf.push_str(&format!("ITEM: UNITS\n{}\n", sys.units.name));
        }
        if self.time {
            buf.push_str(&format!("ITEM: TIME\n{}\n", fmt("%.16g", sys.time())?));
        }
        let d = &sys.domain;
        buf.push_str("ITEM: TIMESTEP\n");
        buf.push_str(&format!("{}\n", sys.step));
        buf.push_str(&format!("ITEM: NUMBER OF {}\n", what));
        buf.push_str(&format!("{}\n", n));
        // A tilted box is written as its bounding box and tilts (`DumpCustom::header_item_triclinic`).
        let (blo, bhi) = d.bounds();
        if d.triclinic {
            buf.push_str(&format!("ITEM: BOX BOUNDS xy xz yz {}\n", d.boundary_string()));
        } else {
            buf.push_str(&format!("ITEM: BOX BOUNDS {}\n", d.boundary_string()));
        }
        for k in 0..3 {
            buf.push_str(&fmt("%-1.16e", blo[k])?);
            buf.push(' ');
            buf.push_str(&fmt("%-1.16e", bhi[k])?);
            if d.triclinic {
                buf.push(' ');
                buf.push_str(&fmt("%-1.16e", [d.xy, d.xz, d.yz][k])?);
            }
            buf.push('\n');
        }
        Ok(())
    }

    /// `DumpLocal::write_header` and `convert_string`: the column words each followed by a space, and every value
    /// too (LAMMPS appends a space to each format), so lines end in a space. `extra[k]` holds column k's rows.
    fn local_text(&mut self, sys: &System, extra: &[Vec<f64>], convs: &[cfmt::Conv]) -> Result<String, DumpError> {
        let rows = extra.first().map_or(0, |c| c.len());
        if extra.iter().any(|c| c.len() != rows) {
            return Err(DumpError::Format("Dump local count is not consistent across input fields".into()));
        }
        let mut buf = String::with_capacity(32 * rows * self.fields.len() + 256);
        if self.header {
            let label = self.label.clone();
            self.header(&mut buf, sys, &label, rows)?;
            buf.push_str(&format!("ITEM: {} {} \n", label, self.columns));
        }
        for r in 0..rows {
            for (c, f) in self.fields.iter().enumerate() {
                match *f {
                    // LAMMPS packs every value as a double and prints `index` through static_cast<int>.
                    Field::Index => convs[c].push_i64(&mut buf, r as i64 + 1),
                    Field::Extra(k) => convs[c].push_f64(&mut buf, extra[k][r]),
                    _ => {}
                }
                buf.push(' ');
            }
            buf.push('\n');
        }
        Ok(buf)
    }

    /// One atom's value of a column, as LAMMPS packs it.
    fn value(&self, sys: &System, a: &Atoms, i: usize, f: Field, extra: &[Vec<f64>]) -> Value {
        let d = &sys.domain;
        match f {
            Field::Id => Value::Int(a.tag[i]),
            Field::Type | Field::Element => Value::Int(a.kind[i] as i64),
            Field::X(k) => Value::Float(a.x[i][k]),
            Field::Xs(k) => Value::Float(d.x2lamda(&a.x[i])[k]),
            Field::Xu(k) if d.triclinic => Value::Float(d.unmap(&a.x[i], &a.image[i])[k]),
            Field::Xu(k) => Value::Float(a.x[i][k] + a.image[i][k] as f64 * d.prd()[k]),
            // `(image & IMGMASK) - IMGMAX` added to the double in two steps: the fraction is first added to the
            // biased count (512 + n with LAMMPS's default 10-bit image fields), rounding to its spacing.
            Field::Xsu(k) => Value::Float(d.x2lamda(&a.x[i])[k] + (IMGMAX + a.image[i][k] as i64) as f64 - IMGMAX as f64),
            Field::Image(k) => Value::Int(a.image[i][k] as i64),
            Field::Proc(p) => Value::Int(p),
            Field::V(k) => Value::Float(a.v[i][k]),
            Field::F(k) => Value::Float(a.f[i][k]),
            Field::Omega(k) => Value::Float(a.omega[i][k]),
            Field::Torque(k) => Value::Float(a.torque[i][k]),
            Field::Radius => Value::Float(a.radius[i]),
            Field::Diameter => Value::Float(2.0 * a.radius[i]),
            Field::Mass => Value::Float(a.rmass[i]),
            Field::Extra(k) => Value::Float(extra.get(k).and_then(|v| v.get(i)).copied().unwrap_or(0.0)),
            Field::Index => Value::Int(i as i64 + 1),
        }
    }

    /// The atoms a snapshot writes, in its order (`DumpCustom::count`, then `Dump::sort`): those of the group
    /// that pass every threshold, in storage order, sorted by ID or stably by a packed column.
    /// `view` is what is written (the wrapped copy under `pbc yes`): the sort reads it, the selection does not.
    fn chosen(&mut self, sys: &System, view: &Atoms, groupbit: u32, extra: &[Vec<f64>], inside: Option<&[bool]>) -> Vec<usize> {
        let a = &sys.atoms;
        let mut keep: Vec<bool> = (0..a.len()).map(|i| a.mask[i] & groupbit != 0 && inside.is_none_or(|r| r.get(i) == Some(&true))).collect();
        let mut thresh = std::mem::take(&mut self.thresh);
        for t in &mut thresh {
            let vals: Vec<f64> = (0..a.len()).map(|i| self.value(sys, a, i, t.field, extra).number()).collect();
            match &mut t.reference {
                Reference::Value(r) => {
                    for i in 0..a.len() {
                        keep[i] = keep[i] && keeps(t.op, vals[i], *r);
                    }
                }
                // The first comparison is with the values themselves; every comparison then stores them.
                Reference::Last { values, first } => {
                    if *first {
                        *first = false;
                        values.clear();
                        values.extend((0..a.len()).map(|i| (a.tag[i], vals[i])));
                    }
                    for i in 0..a.len() {
                        let r = values.get(&a.tag[i]).copied().unwrap_or(0.0);
                        keep[i] = keep[i] && keeps(t.op, vals[i], r);
                    }
                    values.extend((0..a.len()).map(|i| (a.tag[i], vals[i])));
                }
            }
        }
        self.thresh = thresh;
        let mut idx: Vec<usize> = (0..a.len()).filter(|&i| keep[i]).collect();
        match self.sort {
            Sort::Off => {}
            Sort::Id => idx.sort_by_key(|&i| a.tag[i]),
            Sort::Column { col, descending } => {
                let field = self.packed()[col];
                let key: Vec<f64> = idx.iter().map(|&i| self.value(sys, view, i, field, extra).number()).collect();
                let mut order: Vec<usize> = (0..idx.len()).collect();
                // `utils::merge_sort` is stable, and equal (or unordered) values compare as equal.
                let cmp = |x: f64, y: f64| if x < y { std::cmp::Ordering::Less } else if x > y { std::cmp::Ordering::Greater } else { std::cmp::Ordering::Equal };
                if descending {
                    order.sort_by(|&p, &q| cmp(key[q], key[p]));
                } else {
                    order.sort_by(|&p, &q| cmp(key[p], key[q]));
                }
                idx = order.into_iter().map(|p| idx[p]).collect();
            }
        }
        idx
    }

    fn atoms_text(&mut self, sys: &System, a: &Atoms, groupbit: u32, extra: &[Vec<f64>], inside: Option<&[bool]>, convs: &[cfmt::Conv]) -> Result<String, DumpError> {
        let idx = self.chosen(sys, a, groupbit, extra, inside);
        let mut buf = String::with_capacity(64 * idx.len() + 256);
        if self.header {
            self.header(&mut buf, sys, "ATOMS", idx.len())?;
            buf.push_str(&format!("ITEM: ATOMS {}\n", self.columns));
        }
        for &i in &idx {
            for (c, f) in self.fields.iter().enumerate() {
                if *f == Field::Element {
                    buf.push_str(self.type_name(a.kind[i]).as_str());
                } else {
                    match self.value(sys, a, i, *f, extra) {
                        Value::Int(v) => convs[c].push_i64(&mut buf, v),
                        Value::Float(v) => convs[c].push_f64(&mut buf, v),
                    }
                }
                if c + 1 < self.fields.len() {
                    buf.push(' ');
                }
            }
            buf.push('\n');
        }
        Ok(buf)
    }

    /// A type's `element` name: `dump custom`'s default is `C`, `dump xyz`'s the type number.
    fn type_name(&self, kind: usize) -> String {
        match self.typenames.as_ref().and_then(|t| t.get(kind.wrapping_sub(1))) {
            Some(n) => n.clone(),
            None if self.style == Style::Xyz => kind.to_string(),
            None => "C".to_string(),
        }
    }

    /// `dump atom` and `dump xyz`: one printf line per atom (`DumpAtom::convert_*`, `DumpXYZ::convert_string`),
    /// the default `%d %d %g %g %g` (with `%d %d %d` of the images) or `%s %g %g %g`, or the `format line` given.
    fn template_text(&mut self, sys: &System, a: &Atoms, groupbit: u32, extra: &[Vec<f64>], inside: Option<&[bool]>) -> Result<String, DumpError> {
        let idx = self.chosen(sys, a, groupbit, extra, inside);
        let mut buf = String::with_capacity(64 * idx.len() + 256);
        if self.header {
            if self.style == Style::Xyz {
                buf.push_str(&format!("{}\nAtoms. Timestep: {}\n", idx.len(), sys.step));
            } else {
                self.header(&mut buf, sys, "ATOMS", idx.len())?;
                buf.push_str(&format!("ITEM: ATOMS {}\n", self.columns));
            }
        }
        let fmt_err = |e: cfmt::FormatError| DumpError::Format(e.to_string());
        for &i in &idx {
            if self.style == Style::Xyz {
                // The type name is `%s`: the template's first conversion, the coordinates the rest.
                let line = self.format_line.as_deref().unwrap_or("%s %g %g %g");
                let Some(rest) = line.trim_start().strip_prefix("%s") else {
                    return Err(DumpError::Format(format!("dump xyz format line '{}' must start with %s (the element)", line)));
                };
                buf.push_str(&self.type_name(a.kind[i]));
                let vals: Vec<cfmt::Value> = (0..3).map(|k| cfmt::Value::Float(a.x[i][k])).collect();
                buf.push_str(&cfmt::format_line(rest, &vals).map_err(fmt_err)?);
            } else {
                let vals: Vec<cfmt::Value> = self
                    .fields
                    .iter()
                    .map(|f| match self.value(sys, a, i, *f, extra) {
                        Value::Int(v) => cfmt::Value::Int(v),
                        Value::Float(v) => cfmt::Value::Float(v),
                    })
                    .collect();
                let default = if self.image { "%d %d %g %g %g %d %d %d" } else { "%d %d %g %g %g" };
                buf.push_str(&cfmt::format_line(self.format_line.as_deref().unwrap_or(default), &vals).map_err(fmt_err)?);
            }
            buf.push('\n');
        }
        Ok(buf)
    }

    /// Writes one snapshot's text to its file.
    fn emit(&mut self, step: i64, buf: &str) -> Result<(), DumpError> {
        let wr = |e: std::io::Error, name: &str| DumpError::Write(name.to_string(), e.to_string());
        if self.per_step() {
            let name = self.file_for(step);
            self.keep_within_maxfiles(&name);
            let path = std::path::Path::new(&name);
            let r = if self.append {
                crate::outputs::open_text(path, true).map_err(crate::formats::ReplaceError::Create).and_then(|mut f| f.write_all(&self.encoded(buf)).map_err(crate::formats::ReplaceError::Write))
            } else {
                crate::formats::write_replacing(path, &self.encoded(buf), false)
            };
            match r {
                Ok(()) => {}
                Err(crate::formats::ReplaceError::Create(e)) => return Err(DumpError::Open(name.clone(), crate::interpreter::error::io_reason(&e))),
                Err(crate::formats::ReplaceError::Write(e)) => return Err(wr(e, &name)),
            }
        } else {
            self.init()?;
            let name = self.file.clone();
            if let Some(out) = &mut self.out {
                let o = out.out();
                o.write_all(buf.as_bytes()).map_err(|e| wr(e, &name))?;
                o.flush().map_err(|e| wr(e, &name))?;
            }
        }
        self.last_written = Some(step);
        Ok(())
    }

    /// `dump_modify maxfiles`: None keeps every file.
    pub fn set_maxfiles(&mut self, n: Option<usize>) {
        self.maxfiles = n;
        self.kept.clear();
        self.fileidx = 0;
    }

    /// `maxfiles N`: the new file joins the last N, and the oldest of them is removed first once there are N
    /// (`Dump::openfile`'s ring of names). A file already gone is no error, as LAMMPS ignores `remove`'s result.
    fn keep_within_maxfiles(&mut self, name: &str) {
        let Some(n) = self.maxfiles else { return };
        if self.kept.len() < n {
            self.kept.push(name.to_string());
        } else {
            let _ = std::fs::remove_file(&self.kept[self.fileidx]);
            self.kept[self.fileidx] = name.to_string();
            self.fileidx = (self.fileidx + 1) % n;
        }
    }

    /// A per-step file's bytes: the text, or its gzip stream.
    fn encoded(&self, buf: &str) -> Vec<u8> {
        if !self.compressed() {
            return buf.as_bytes().to_vec();
        }
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(6));
        // Writing to memory cannot fail.
        let _ = gz.write_all(buf.as_bytes());
        gz.finish().unwrap_or_default()
    }

    pub fn flush(&mut self) {
        if let Some(o) = &mut self.out {
            let _ = o.out().flush();
        }
    }

    /// Closes the file for good (`undump`, the end of `write_dump`): a gzip stream gets its trailer.
    pub fn close(&mut self) {
        match self.out.take() {
            Some(Sink::Gzip(g)) => {
                let _ = g.finish().and_then(|mut w| w.flush());
            }
            Some(Sink::Plain(mut w)) => {
                let _ = w.flush();
            }
            None => {}
        }
    }
}
