//! `dump custom` and `dump local` text snapshots (`src/dump_custom.cpp`, `dump_local.cpp`, `src/dump.cpp`): `*`
//! per-step files, `%d`/`%g` defaults, `dump_modify format`, `sort id`, box bounds `%-1.16e`.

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
    Xu(usize),
    Image(usize),
    V(usize),
    F(usize),
    Omega(usize),
    Torque(usize),
    Radius,
    Diameter,
    Mass,
    /// A column the interpreter evaluates (`c_ID`, `c_ID[N]`, `v_name`): the k-th of `DumpCustom::extra`.
    Extra(usize),
    /// `dump local`'s `index`: the row's number, from 1.
    Index,
}

impl Field {
    pub fn parse(word: &str) -> Option<Field> {
        Some(match word {
            "id" => Field::Id,
            "type" => Field::Type,
            "x" => Field::X(0),
            "y" => Field::X(1),
            "z" => Field::X(2),
            "xu" => Field::Xu(0),
            "yu" => Field::Xu(1),
            "zu" => Field::Xu(2),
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
            _ => return None,
        })
    }

    pub const NAMES: &'static [&'static str] = &[
        "id", "type", "x", "y", "z", "xu", "yu", "zu", "ix", "iy", "iz", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz", "tqx", "tqy",
        "tqz", "radius", "diameter", "mass",
    ];

    pub fn is_int(self) -> bool {
        matches!(self, Field::Id | Field::Type | Field::Image(_) | Field::Index)
    }
}

enum Value {
    Int(i64),
    Float(f64),
}

pub struct DumpCustom {
    pub id: String,
    pub group: String,
    pub every: i64,
    pub file: String,
    pub fields: Vec<Field>,
    pub columns: String,
    pub format_line: Option<Vec<String>>,
    pub format_float: Option<String>,
    pub format_int: Option<String>,
    pub format_column: Vec<Option<String>>,
    /// The words of the `Field::Extra` columns, in order.
    pub extra: Vec<String>,
    pub sort_id: bool,
    pub first: bool,
    pub pad: usize,
    /// Last step written, so a run boundary never duplicates a snapshot.
    pub last_written: Option<i64>,
    /// `dump local`: rows of local computes (`Field::Extra` columns hold them, one value per row) instead of atoms.
    pub local: bool,
    out: Option<BufWriter<File>>,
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
            every,
            file,
            fields,
            columns,
            format_line: None,
            format_float: None,
            format_int: None,
            format_column: vec![None; n],
            extra: Vec::new(),
            sort_id: false,
            first: false,
            pad: 0,
            last_written: None,
            local: false,
            out: None,
        }
    }

    fn per_step(&self) -> bool {
        self.file.contains('*')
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
    /// (LAMMPS's `Output::setup`: `last_dump < 0 && first_flag`).
    pub fn due(&self, step: i64, setup: bool) -> bool {
        (self.every > 0 && step % self.every == 0 && self.last_written != Some(step)) || (setup && self.first && self.last_written.is_none())
    }

    /// Run init: a single-file dump opens (and truncates) its file at the first run.
    pub fn init(&mut self) -> Result<(), DumpError> {
        if !self.per_step() && self.out.is_none() {
            let f = File::create(&self.file).map_err(|e| DumpError::Open(self.file.clone(), crate::interpreter::error::io_reason(&e)))?;
            self.out = Some(BufWriter::new(f));
        }
        Ok(())
    }

    fn formats(&self) -> Result<Vec<String>, DumpError> {
        let defaults: Vec<String> = match &self.format_line {
            Some(words) => {
                if words.len() < self.fields.len() {
                    return Err(DumpError::FormatShort);
                }
                words.clone()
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
    /// looks whole.
    pub fn write(&mut self, sys: &System, groupbit: u32, extra: &[Vec<f64>]) -> Result<(), DumpError> {
        let step = sys.step;
        // Each column's conversion parsed once per write (it was parsed, and its text allocated, per value: a
        // %.17g dump of the full box took 45 ms against lmp's 11).
        let convs: Vec<cfmt::Conv> = self
            .formats()?
            .iter()
            .zip(&self.fields)
            .map(|(f, field)| if field.is_int() { cfmt::Conv::int(f) } else { cfmt::Conv::float(f) })
            .collect::<Result<_, _>>()
            .map_err(|e| DumpError::Format(e.to_string()))?;
        let buf = if self.local { self.local_text(sys, extra, &convs)? } else { self.atoms_text(sys, groupbit, extra, &convs)? };
        self.emit(step, &buf)
    }

    /// The header every snapshot starts with, up to and with the box bounds; `what` is `ATOMS` or `ENTRIES`.
    fn header(buf: &mut String, sys: &System, what: &str, n: usize) -> Result<(), DumpError> {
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
            let lo = cfmt::format_f64("%-1.16e", blo[k]).map_err(|e| DumpError::Format(e.to_string()))?;
            let hi = cfmt::format_f64("%-1.16e", bhi[k]).map_err(|e| DumpError::Format(e.to_string()))?;
            buf.push_str(&lo);
            buf.push(' ');
            buf.push_str(&hi);
            if d.triclinic {
                let t = cfmt::format_f64("%-1.16e", [d.xy, d.xz, d.yz][k]).map_err(|e| DumpError::Format(e.to_string()))?;
                buf.push(' ');
                buf.push_str(&t);
            }
            buf.push('\n');
        }
        Ok(())
    }

    /// `DumpLocal::write_header` and `convert_string`: the column words each followed by a space, and every value
    /// too (LAMMPS appends a space to each format), so lines end in a space. `extra[k]` holds column k's rows.
    fn local_text(&self, sys: &System, extra: &[Vec<f64>], convs: &[cfmt::Conv]) -> Result<String, DumpError> {
        let rows = extra.first().map_or(0, |c| c.len());
        if extra.iter().any(|c| c.len() != rows) {
            return Err(DumpError::Format("Dump local count is not consistent across input fields".into()));
        }
        let mut buf = String::with_capacity(32 * rows * self.fields.len() + 256);
        Self::header(&mut buf, sys, "ENTRIES", rows)?;
        buf.push_str(&format!("ITEM: ENTRIES {} \n", self.columns));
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

    fn atoms_text(&self, sys: &System, groupbit: u32, extra: &[Vec<f64>], convs: &[cfmt::Conv]) -> Result<String, DumpError> {
        let a = &sys.atoms;
        let mut idx: Vec<usize> = (0..a.len()).filter(|&i| a.mask[i] & groupbit != 0).collect();
        if self.sort_id {
            idx.sort_by_key(|&i| a.tag[i]);
        }
        let d = &sys.domain;
        let mut buf = String::with_capacity(64 * idx.len() + 256);
        Self::header(&mut buf, sys, "ATOMS", idx.len())?;
        buf.push_str(&format!("ITEM: ATOMS {}\n", self.columns));
        let prd = d.prd();
        for &i in &idx {
            for (c, f) in self.fields.iter().enumerate() {
                let val = match *f {
                    Field::Id => Value::Int(a.tag[i]),
                    Field::Type => Value::Int(a.kind[i] as i64),
                    Field::X(k) => Value::Float(a.x[i][k]),
                    Field::Xu(k) if d.triclinic => Value::Float(d.unmap(&a.x[i], &a.image[i])[k]),
                    Field::Xu(k) => Value::Float(a.x[i][k] + a.image[i][k] as f64 * prd[k]),
                    Field::Image(k) => Value::Int(a.image[i][k] as i64),
                    Field::V(k) => Value::Float(a.v[i][k]),
                    Field::F(k) => Value::Float(a.f[i][k]),
                    Field::Omega(k) => Value::Float(a.omega[i][k]),
                    Field::Torque(k) => Value::Float(a.torque[i][k]),
                    Field::Radius => Value::Float(a.radius[i]),
                    Field::Diameter => Value::Float(2.0 * a.radius[i]),
                    Field::Mass => Value::Float(a.rmass[i]),
                    Field::Extra(k) => Value::Float(extra.get(k).and_then(|v| v.get(i)).copied().unwrap_or(0.0)),
                    Field::Index => Value::Int(i as i64 + 1),
                };
                match val {
                    Value::Int(v) => convs[c].push_i64(&mut buf, v),
                    Value::Float(v) => convs[c].push_f64(&mut buf, v),
                }
                if c + 1 < self.fields.len() {
                    buf.push(' ');
                }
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
            match crate::formats::write_replacing(std::path::Path::new(&name), buf.as_bytes(), false) {
                Ok(()) => {}
                Err(crate::formats::ReplaceError::Create(e)) => return Err(DumpError::Open(name.clone(), crate::interpreter::error::io_reason(&e))),
                Err(crate::formats::ReplaceError::Write(e)) => return Err(wr(e, &name)),
            }
        } else {
            self.init()?;
            let name = self.file.clone();
            if let Some(out) = &mut self.out {
                out.write_all(buf.as_bytes()).map_err(|e| wr(e, &name))?;
                out.flush().map_err(|e| wr(e, &name))?;
            }
        }
        self.last_written = Some(step);
        Ok(())
    }

    pub fn flush(&mut self) {
        if let Some(o) = &mut self.out {
            let _ = o.flush();
        }
    }
}
