//! What a fix gives other commands to read (LAMMPS's `Fix` output flags and `compute_scalar`, `compute_vector`,
//! `compute_array`, `vector_atom` / `array_atom`): its shape, whether each value is extensive (thermo divides those
//! by the atom count under `thermo_modify norm yes`) and at which steps the values are current (`global_freq`,
//! `peratom_freq`). Thermo columns, formulas, compute reduce, dump columns and fix ave/time read a fix through it.

/// Whether the values of a global vector or array are extensive (LAMMPS's `extvector` / `extlist`, `extarray`).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum Extensive {
    #[default]
    No,
    Yes,
    /// One flag per element of the vector (`extvector = -1` with `extlist`).
    Each(Vec<bool>),
}

impl Extensive {
    /// Whether element `i` (from 0) is extensive.
    pub fn of(&self, i: usize) -> bool {
        match self {
            Extensive::No => false,
            Extensive::Yes => true,
            Extensive::Each(v) => v.get(i).copied().unwrap_or(false),
        }
    }
}

/// The outputs a fix declares (its constructor's `scalar_flag`, `vector_flag`, `size_vector`, ...).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    pub scalar: bool,
    pub extscalar: bool,
    /// Length of the global vector (0: none).
    pub vector: usize,
    pub extvector: Extensive,
    /// Rows and columns of the global array ((0, 0): none).
    pub array: (usize, usize),
    pub extarray: bool,
    /// Per-atom columns: `None` no per-atom output, `Some(0)` a per-atom vector, `Some(n)` an n-column array.
    pub peratom: Option<usize>,
    /// The global values are current at multiples of this step (LAMMPS's `global_freq`, 1 by default).
    pub global_freq: i64,
    /// The per-atom values are current at multiples of this step (`peratom_freq`).
    pub peratom_freq: i64,
}

/// A fix whose values others read. Indices count from 0, as LAMMPS's `compute_vector(i)`.
pub trait FixValues {
    fn outputs(&self) -> Outputs;
    fn scalar(&self) -> f64 {
        0.0
    }
    fn vector(&self, _i: usize) -> f64 {
        0.0
    }
    fn array(&self, _i: usize, _j: usize) -> f64 {
        0.0
    }
    /// The per-atom values, rows following their atoms by tag.
    fn peratom_values(&self) -> Option<&super::ave_atom::PerAtomValues> {
        None
    }
}

/// A reference `f_ID`, `f_ID[I]` or `f_ID[I][J]` (indices from 1, as written), read by the checks below.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    Scalar,
    Vector(usize),
    Array(usize, usize),
}

impl Element {
    /// `f_ID`, `f_ID[I]`, `f_ID[I][J]` after the prefix: the ID and the element, None when the brackets do not
    /// hold positive integers.
    pub fn parse(rest: &str) -> Option<(&str, Element)> {
        let Some((id, tail)) = rest.split_once('[') else { return Some((rest, Element::Scalar)) };
        let (i, tail) = tail.split_once(']')?;
        let i: usize = i.parse().ok().filter(|&i| i > 0)?;
        if tail.is_empty() {
            return Some((id, Element::Vector(i)));
        }
        let j: usize = tail.strip_prefix('[')?.strip_suffix(']')?.parse().ok().filter(|&j| j > 0)?;
        Some((id, Element::Array(i, j)))
    }

    /// The value of this element of `fix` (after `check`).
    pub fn value(self, fix: &dyn FixValues) -> f64 {
        match self {
            Element::Scalar => fix.scalar(),
            Element::Vector(i) => fix.vector(i - 1),
            Element::Array(i, j) => fix.array(i - 1, j - 1),
        }
    }

    /// Whether this element is extensive (`Thermo::compute_fix`'s normalisation).
    pub fn extensive(self, o: &Outputs) -> bool {
        match self {
            Element::Scalar => o.extscalar,
            Element::Vector(i) => o.extvector.of(i - 1),
            Element::Array(..) => o.extarray,
        }
    }

    /// `Thermo::parse_fields`' checks of a fix column, in LAMMPS's words.
    pub fn check_thermo(self, o: &Outputs) -> Result<(), &'static str> {
        match self {
            Element::Scalar if !o.scalar => Err("Thermo fix does not compute scalar"),
            Element::Vector(_) if o.vector == 0 => Err("Thermo fix does not compute vector"),
            Element::Vector(i) if i > o.vector => Err("Thermo fix vector is accessed out-of-range"),
            Element::Array(..) if o.array.0 == 0 => Err("Thermo fix does not compute array"),
            Element::Array(i, j) if i > o.array.0 || j > o.array.1 => Err("Thermo fix array is accessed out-of-range"),
            _ => Ok(()),
        }
    }

    /// `Variable::evaluate`'s checks of `f_ID`, `f_ID[I]`, `f_ID[I][J]` in an equal-style formula at `step`
    /// (`running`: LAMMPS's `update->whichflag > 0`), in its words.
    pub fn check_equal(self, o: &Outputs, running: bool, step: i64) -> Result<(), &'static str> {
        let stale = running && o.global_freq > 0 && step % o.global_freq != 0;
        match self {
            Element::Scalar if o.scalar => {}
            Element::Vector(i) if o.vector > 0 => {
                if i > o.vector {
                    return Err("Variable formula fix vector is accessed out-of-range");
                }
            }
            Element::Array(i, j) if o.array.0 > 0 => {
                if i > o.array.0 || j > o.array.1 {
                    return Err("Variable formula fix array is accessed out-of-range");
                }
            }
            Element::Scalar if o.vector > 0 || o.array.0 > 0 => return Err("Fix global vector in equal-style variable formula"),
            Element::Scalar if o.peratom == Some(0) => return Err("Per-atom fix in equal-style variable formula"),
            Element::Vector(_) if o.peratom.is_some_and(|n| n > 0) => return Err("Per-atom fix in equal-style variable formula"),
            _ => return Err("Mismatched fix in variable formula"),
        }
        if stale {
            return Err("Fix in variable not computed at a compatible time");
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_parse_as_lammps_reads_them() {
        assert_eq!(Element::parse("ave"), Some(("ave", Element::Scalar)));
        assert_eq!(Element::parse("ave[2]"), Some(("ave", Element::Vector(2))));
        assert_eq!(Element::parse("ave[2][3]"), Some(("ave", Element::Array(2, 3))));
        assert_eq!(Element::parse("ave[0]"), None);
        assert_eq!(Element::parse("ave[x]"), None);
    }

    #[test]
    fn a_value_read_between_its_steps_is_refused_during_a_run_only() {
        let o = Outputs { scalar: true, global_freq: 20, ..Outputs::default() };
        assert_eq!(Element::Scalar.check_equal(&o, true, 10), Err("Fix in variable not computed at a compatible time"));
        assert_eq!(Element::Scalar.check_equal(&o, true, 20), Ok(()));
        assert_eq!(Element::Scalar.check_equal(&o, false, 10), Ok(()));
    }
}
