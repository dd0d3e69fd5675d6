//! What the analyses require of a snapshot before they compute anything: a box with lo < hi on every axis,
//! finite positions, finite non-negative radii, and bin counts a machine can hold. A dump from a run that blew up
//! holds `nan` or `inf` (LAMMPS writes them as it finds them); these checks name the line instead of letting the
//! NaN reach `summary.csv` with exit status 0, or a bin count from a 1e300 height abort the allocation.

use std::path::Path;

use super::AnalysisError;
use crate::formats::dump_text::Snapshot;

/// Bins of one profile or map beyond which the request is a mistake (a `--bin` of 1e-12, a grain at z = 1e300):
/// 10^7 bins of f64 are 80 MB, far finer than any dump of grains can fill.
pub const MAX_BINS: f64 = 1e7;

/// The box and the per-atom columns the analyses read (`x y z` or their variants, `radius` or `diameter`).
pub fn snapshot(s: &Snapshot, file: &Path) -> Result<(), AnalysisError> {
    let at = |line: usize, message: String| AnalysisError::At { file: file.to_path_buf(), line, message };
    for a in 0..3 {
        let (lo, hi) = (s.lo[a], s.hi[a]);
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(at(s.line + 5 + a, format!("step {}: box bounds of axis {} are {lo} {hi}: lo must be below hi, both finite", s.step, ["x", "y", "z"][a])));
        }
    }
    let id = s.column("id");
    let who = |i: usize| match id {
        Some(id) => format!("atom row {} (id {})", i + 1, id[i]),
        None => format!("atom row {}", i + 1),
    };
    let names = [["x", "y", "z"], ["xu", "yu", "zu"], ["xs", "ys", "zs"], ["xsu", "ysu", "zsu"]];
    for set in names {
        for name in set {
            if let Some(c) = s.column(name) {
                if let Some(i) = c.iter().position(|v| !v.is_finite()) {
                    return Err(at(s.row_line(i), format!("step {}: {}: {name} is {}", s.step, who(i), c[i])));
                }
            }
        }
    }
    for name in ["radius", "diameter"] {
        if let Some(c) = s.column(name) {
            // A grain's volume (r cubed) must be a number too: Φ and the barycentre weigh by it.
            if let Some(i) = c.iter().position(|v| !(v.is_finite() && *v >= 0.0 && (v * v * v).is_finite())) {
                return Err(at(s.row_line(i), format!("step {}: {}: {name} is {}; it must be finite, not negative, and small enough that its cube is finite", s.step, who(i), g(c[i]))));
            }
        }
    }
    Ok(())
}

/// A number for a message: plain when of ordinary size, in exponent form when not (1e300 has 301 digits).
pub fn g(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The number of bins of `width` that cover `span`, or the error saying what was asked (`what` names the
/// profile, `why` how the width came about).
pub fn bins(span: f64, width: f64, what: &str, why: &str, file: &Path) -> Result<usize, AnalysisError> {
    let n = (span / width).ceil().max(1.0);
    // Negated so that a NaN width or count is refused too.
    if !(width > 0.0 && width.is_finite() && n <= MAX_BINS) {
        return Err(AnalysisError::Input {
            file: file.to_path_buf(),
            message: format!("{what} would need {n:e} bins of width {width:e} over {span:e} ({why}); at most {MAX_BINS:e}"),
        });
    }
    Ok(n as usize)
}
