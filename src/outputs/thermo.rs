//! Thermo lines (`src/thermo.cpp`, 29Sep2021 formats): header of keywords each followed by a
//! space, values `%8d` / `%12.8g` each followed by a space, `thermo_modify norm/format`.

use crate::formats::cfmt;

/// Value kinds decide the default format, as `vtype` in LAMMPS.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Int,
    Float,
}

#[derive(Clone, Debug)]
pub struct Column {
    /// The keyword as written (`step`, `ke`, `v_kine`, ...).
    pub keyword: String,
    pub header: String,
    pub kind: Kind,
    /// Extensive energies are divided by the atom count when `norm` is on.
    pub extensive: bool,
}

/// Thermo keyword table: keyword -> (header, kind, extensive).
pub fn column(keyword: &str) -> Option<Column> {
    let (h, k, e) = match keyword {
        "step" => ("Step", Kind::Int, false),
        "elapsed" => ("Elapsed", Kind::Int, false),
        "elaplong" => ("Elaplong", Kind::Int, false),
        "dt" => ("Dt", Kind::Float, false),
        "time" => ("Time", Kind::Float, false),
        "cpu" => ("CPU", Kind::Float, false),
        "cpuremain" => ("CPULeft", Kind::Float, false),
        "part" => ("Part", Kind::Int, false),
        "atoms" => ("Atoms", Kind::Int, false),
        "temp" => ("Temp", Kind::Float, false),
        "press" => ("Press", Kind::Float, false),
        "pe" => ("PotEng", Kind::Float, true),
        "ke" => ("KinEng", Kind::Float, true),
        "etotal" => ("TotEng", Kind::Float, true),
        "evdwl" => ("E_vdwl", Kind::Float, true),
        "ecoul" => ("E_coul", Kind::Float, true),
        "epair" => ("E_pair", Kind::Float, true),
        "emol" => ("E_mol", Kind::Float, true),
        "vol" => ("Volume", Kind::Float, false),
        "lx" => ("Lx", Kind::Float, false),
        "ly" => ("Ly", Kind::Float, false),
        "lz" => ("Lz", Kind::Float, false),
        "xlo" => ("Xlo", Kind::Float, false),
        "xhi" => ("Xhi", Kind::Float, false),
        "ylo" => ("Ylo", Kind::Float, false),
        "yhi" => ("Yhi", Kind::Float, false),
        "zlo" => ("Zlo", Kind::Float, false),
        "zhi" => ("Zhi", Kind::Float, false),
        "pxx" => ("Pxx", Kind::Float, false),
        "pyy" => ("Pyy", Kind::Float, false),
        "pzz" => ("Pzz", Kind::Float, false),
        "pxy" => ("Pxy", Kind::Float, false),
        "pxz" => ("Pxz", Kind::Float, false),
        "pyz" => ("Pyz", Kind::Float, false),
        "xy" => ("Xy", Kind::Float, false),
        "xz" => ("Xz", Kind::Float, false),
        "yz" => ("Yz", Kind::Float, false),
        "cella" => ("Cella", Kind::Float, false),
        "cellb" => ("Cellb", Kind::Float, false),
        "cellc" => ("Cellc", Kind::Float, false),
        "cellalpha" => ("CellAlpha", Kind::Float, false),
        "cellbeta" => ("CellBeta", Kind::Float, false),
        "cellgamma" => ("CellGamma", Kind::Float, false),
        "nbuild" => ("Nbuild", Kind::Int, false),
        "ndanger" => ("Ndanger", Kind::Int, false),
        _ => {
            if let Some(name) = keyword.strip_prefix("v_") {
                return Some(Column { keyword: keyword.to_string(), header: format!("v_{}", name), kind: Kind::Float, extensive: false });
            }
            return None;
        }
    };
    Some(Column { keyword: keyword.to_string(), header: h.to_string(), kind: k, extensive: e })
}

#[derive(Clone, Debug)]
pub struct Thermo {
    pub every: i64,
    pub columns: Vec<Column>,
    /// `thermo_style one` (gets a Volume column when the box changes).
    pub style_one: bool,
    pub norm: Option<bool>,
    pub format_float: Option<String>,
    pub format_int: Option<String>,
    pub format_line: Option<Vec<String>>,
    pub format_column: Vec<(usize, String)>,
    /// A `thermo_modify` changed this style's settings (a new `thermo_style` then warns that they are lost).
    pub modified: bool,
    /// This Thermo has said that later warnings will be suppressed (LAMMPS's `warnbefore`; a new thermo_style
    /// is a new Thermo).
    pub warned_cap: bool,
    /// `thermo_modify temp ID`: the temperature compute of temp, ke, etotal and press (None: thermo_temp).
    pub temp: Option<String>,
    /// `thermo_modify press ID`: the pressure compute of press and pxx ... pyz (None: thermo_press).
    pub press: Option<String>,
    /// `thermo_modify lost`: what a thermo line does when atoms were lost (LAMMPS's `lostflag`).
    pub lost: LostPolicy,
    /// This Thermo has warned about lost atoms once (LAMMPS's `lostbefore`; `lost warn` warns once).
    pub lost_warned: bool,
}

/// `thermo_modify lost error|warn|ignore` (`Thermo::lost_check`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LostPolicy {
    #[default]
    Error,
    Warn,
    Ignore,
}

impl Default for Thermo {
    fn default() -> Self {
        Thermo {
            every: 0,
            columns: one_columns(false),
            style_one: true,
            norm: None,
            format_float: None,
            format_int: None,
            format_line: None,
            format_column: Vec::new(),
            modified: false,
            warned_cap: false,
            temp: None,
            press: None,
            lost: LostPolicy::Error,
            lost_warned: false,
        }
    }
}

pub fn one_columns(with_volume: bool) -> Vec<Column> {
    let mut k = vec!["step", "temp", "epair", "emol", "etotal", "press"];
    if with_volume {
        k.push("vol");
    }
    k.into_iter().filter_map(column).collect()
}

impl Thermo {
    /// Whether `norm` is on: default yes for lj units only.
    pub fn normflag(&self, units_lj: bool) -> bool {
        self.norm.unwrap_or(units_lj)
    }

    pub fn header(&self) -> String {
        let mut s = String::new();
        for c in &self.columns {
            s.push_str(&c.header);
            s.push(' ');
        }
        s.push('\n');
        s
    }

    /// Formats one line from the evaluated values (same order as the columns).
    pub fn line(&self, values: &[f64]) -> Result<String, cfmt::FormatError> {
        let mut s = String::new();
        for (i, (c, &v)) in self.columns.iter().zip(values).enumerate() {
            let col_fmt = self.format_column.iter().find(|(k, _)| *k == i + 1).map(|(_, f)| f.clone());
            let line_fmt = self.format_line.as_ref().and_then(|w| w.get(i).cloned());
            let fmt = match c.kind {
                Kind::Float => col_fmt.or(self.format_float.clone()).or(line_fmt).unwrap_or_else(|| "%12.8g".into()),
                Kind::Int => col_fmt.or(self.format_int.clone()).or(line_fmt).unwrap_or_else(|| "%8d".into()),
            };
            let text = match c.kind {
                Kind::Float => cfmt::format_f64(&fmt, v)?,
                Kind::Int => {
                    let fmt = if fmt == "%8d" { "%8ld".to_string() } else { fmt };
                    cfmt::format_i64(&fmt, v as i64)?
                }
            };
            s.push_str(&text);
            s.push(' ');
        }
        s.push('\n');
        Ok(s)
    }
}
