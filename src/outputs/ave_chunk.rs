//! The file of `fix ave/chunk ... file F` (`FixAveChunk`'s constructor and `end_of_step`): three header lines
//! (or `title1..3`), then per block a line `step nchunk total-count` and a row per chunk with its number, its
//! original ID under `compress yes`, its coordinates, its count and the values, in LAMMPS's printf formats.

use crate::formats::cfmt::{self, Value};

/// The default header lines: `values` are the value words as the deck wrote them (after `[*]` expansion).
pub fn header(fix: &str, group: &str, compress: bool, ncoord: usize, values: &[String], titles: &[Option<String>; 3]) -> String {
    let mut out = String::new();
    match &titles[0] {
        Some(t) => out.push_str(&format!("{}\n", t)),
        None => out.push_str(&format!("# Chunk-averaged data for fix {} and group {}\n", fix, group)),
    }
    match &titles[1] {
        Some(t) => out.push_str(&format!("{}\n", t)),
        None => out.push_str("# Timestep Number-of-chunks Total-count\n"),
    }
    match &titles[2] {
        Some(t) => out.push_str(&format!("{}\n", t)),
        None => {
            out.push_str("# Chunk");
            if compress {
                out.push_str(" OrigID");
            }
            for k in 1..=ncoord {
                out.push_str(&format!(" Coord{}", k));
            }
            out.push_str(" Ncount");
            for v in values {
                out.push(' ');
                out.push_str(v);
            }
            out.push('\n');
        }
    }
    out
}

/// One finished block. `coord`: each chunk's coordinates, indexed by original chunk; `chunk_id`: under
/// compress, each chunk's original ID. `format`: the printf conversion of each value (default ` %g`).
pub struct Block<'a> {
    pub step: i64,
    pub count_total: &'a [f64],
    pub values_total: &'a [Vec<f64>],
    pub normcount: f64,
    pub coord: &'a [Vec<f64>],
    pub chunk_id: Option<&'a [i32]>,
    pub format: &'a str,
}

pub fn block(b: &Block) -> Result<String, cfmt::FormatError> {
    let nchunk = b.count_total.len();
    let g = |v: f64| cfmt::g(v, 6);
    // The total count is the sum of the totals, not divided by the number of blocks averaged (LAMMPS's).
    let count = b.count_total.iter().fold(0.0, |s, c| s + c);
    let mut out = format!("{} {} {}\n", b.step, nchunk, g(count));
    for m in 0..nchunk {
        out.push_str(&format!("  {}", m + 1));
        let coord = match b.chunk_id {
            Some(ids) => {
                out.push_str(&format!(" {}", ids[m]));
                b.coord.get((ids[m] - 1) as usize)
            }
            None => b.coord.get(m),
        };
        for c in coord.into_iter().flatten() {
            out.push(' ');
            out.push_str(&g(*c));
        }
        out.push(' ');
        out.push_str(&g(b.count_total[m] / b.normcount));
        for v in &b.values_total[m] {
            out.push_str(&cfmt::format_line(b.format, &[Value::Float(v / b.normcount)])?);
        }
        out.push('\n');
    }
    Ok(out)
}
