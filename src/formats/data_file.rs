//! LAMMPS data files for `atom_style sphere` (`src/read_data.cpp`, `atom_vec_sphere.cpp`):
//! header counts and box, `Atoms` (`id type diameter density x y z [ix iy iz]`) and
//! `Velocities` (`id vx vy vz wx wy wz`). Plain data in, plain data out: no engine types.

use std::path::Path;

#[derive(Clone, Debug, PartialEq)]
pub struct AtomRow {
    pub id: i64,
    pub kind: usize,
    pub diameter: f64,
    pub density: f64,
    pub x: [f64; 3],
    pub image: [i32; 3],
    pub line: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct VelocityRow {
    pub id: i64,
    pub v: [f64; 3],
    pub omega: [f64; 3],
    pub line: usize,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct DataFile {
    pub natoms: usize,
    pub ntypes: usize,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// The `xy xz yz` header line of a tilted box.
    pub tilt: Option<[f64; 3]>,
    pub atoms: Vec<AtomRow>,
    pub velocities: Vec<VelocityRow>,
    /// Style hint after `Atoms #`, if any.
    pub style_hint: Option<String>,
    pub has_image_flags: bool,
}

#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{message} (data file {file}, line {line})")]
pub struct DataError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

fn num<T: std::str::FromStr>(w: &str) -> Option<T> {
    w.parse::<T>().ok()
}

/// Parses a float the way LAMMPS's `utils::numeric` accepts it (rejects trailing garbage).
fn float(w: &str) -> Option<f64> {
    let v: f64 = w.parse().ok()?;
    Some(v)
}

pub fn read(path: &Path) -> Result<DataFile, DataError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| DataError { file: file.clone(), line: 0, message: format!("Cannot open file {}: {}", file, crate::interpreter::error::io_reason(&e)) })?;
    // LAMMPS reads bytes: a stray non-UTF-8 byte is just an unknown word, reported with its line.
    parse(&String::from_utf8_lossy(&bytes), &file)
}

pub fn parse(text: &str, file: &str) -> Result<DataFile, DataError> {
    let err = |line: usize, message: String| DataError { file: file.to_string(), line, message };
    let lines: Vec<&str> = text.lines().collect();
    let mut d = DataFile { lo: [-0.5; 3], hi: [0.5; 3], ..Default::default() };
    let mut i = 1; // the first line is the title, always skipped
    // Header: until the first line that is not a header keyword.
    let mut section: Option<(String, Option<String>, usize)> = None;
    while i < lines.len() {
        let raw = lines[i];
        let body = raw.split('#').next().unwrap_or("").trim();
        if body.is_empty() {
            i += 1;
            continue;
        }
        let w: Vec<&str> = body.split_whitespace().collect();
        let n = i + 1;
        if w.len() == 2 && w[1] == "atoms" {
            d.natoms = num(w[0]).ok_or_else(|| err(n, format!("Invalid atom count '{}'", w[0])))?;
        } else if w.len() == 3 && w[1] == "atom" && w[2] == "types" {
            d.ntypes = num(w[0]).ok_or_else(|| err(n, format!("Invalid atom type count '{}'", w[0])))?;
        } else if w.len() == 4 && w[3].len() == 3 && ["xhi", "yhi", "zhi"].contains(&w[3]) {
            let k = match w[3] {
                "xhi" => 0,
                "yhi" => 1,
                _ => 2,
            };
            d.lo[k] = float(w[0]).filter(|v| v.is_finite()).ok_or_else(|| err(n, format!("Invalid box bound '{}'", w[0])))?;
            d.hi[k] = float(w[1]).filter(|v| v.is_finite()).ok_or_else(|| err(n, format!("Invalid box bound '{}'", w[1])))?;
            // `Domain::set_initial_box`; an inverted box would also make periodic wrapping loop forever.
            if d.lo[k] >= d.hi[k] {
                return Err(err(n, format!("Box bounds are invalid or missing: {} {} gives {} >= {}", w[2], w[3], w[0], w[1])));
            }
        } else if w.len() >= 2 && ["bonds", "angles", "dihedrals", "impropers"].contains(&w[w.len() - 1]) && num::<u64>(w[0]).is_some() {
            if num::<u64>(w[0]) != Some(0) {
                return Err(err(n, format!("{} are not supported by atom_style sphere", w[w.len() - 1])));
            }
        } else if w.len() >= 3 && w.last() == Some(&"types") {
            // bond/angle/... type counts: irrelevant for sphere.
        } else if w.len() == 6 && w[3..] == ["xy", "xz", "yz"] {
            let mut t = [0.0; 3];
            for k in 0..3 {
                t[k] = float(w[k]).filter(|v| v.is_finite()).ok_or_else(|| err(n, format!("Invalid tilt factor '{}'", w[k])))?;
            }
            d.tilt = Some(t);
        } else {
            let hint = raw.split_once('#').map(|(_, h)| h.trim().to_string()).filter(|h| !h.is_empty());
            section = Some((body.to_string(), hint, n));
            i += 1;
            break;
        }
        i += 1;
    }
    if section.is_none() && d.natoms > 0 {
        // The header ended with the file: the Atoms section it announces is missing (`ReadData::header`).
        return Err(err(lines.len().max(1), "Unexpected end of data file".into()));
    }
    if lines.iter().skip(1).all(|l| l.split('#').next().unwrap_or("").trim().is_empty()) {
        return Err(err(lines.len().max(1), "Unexpected end of data file".into()));
    }
    if d.natoms > 0 && d.ntypes == 0 {
        return Err(err(i, "Invalid atom type count 0".into()));
    }
    // Whether the Atoms section has been read (LAMMPS's `atomflag`).
    let mut atoms_read = false;
    while let Some((name, hint, at)) = section.take() {
        // Section body: skip one blank line, then rows until the next keyword or EOF.
        let mut rows: Vec<(usize, Vec<&str>)> = Vec::new();
        while i < lines.len() && lines[i].trim().is_empty() {
            i += 1;
        }
        // LAMMPS reads a section as it comes (`ReadData::command`), so velocities need their atoms first.
        if name == "Velocities" && !atoms_read {
            return Err(err(at, "Must read Atoms before Velocities".into()));
        }
        let expected = match name.as_str() {
            "Atoms" | "Velocities" => d.natoms,
            _ => return Err(err(at, format!("Unknown identifier in data file: {}", name))),
        };
        // LAMMPS's words: "Unexpected end of data file" when a section has no rows at all, else the
        // short chunk fails its format check ("Incorrect atom format in data file"); we add the count.
        let short = if name == "Atoms" { "Incorrect atom format in data file" } else { "Incorrect velocity format in data file" };
        while rows.len() < expected {
            if i >= lines.len() {
                if rows.is_empty() {
                    return Err(err(i, format!("Unexpected end of data file while reading section {} (0 of {} lines)", name, expected)));
                }
                return Err(err(i, format!("{}: the file ends after {} of {} lines of section {}", short, rows.len(), expected, name)));
            }
            let body = lines[i].split('#').next().unwrap_or("");
            let w: Vec<&str> = body.split_whitespace().collect();
            if w.is_empty() {
                return Err(err(i + 1, format!("{}: blank line after {} of {} lines of section {}", short, rows.len(), expected, name)));
            }
            rows.push((i + 1, w));
            i += 1;
        }
        match name.as_str() {
            "Atoms" => {
                atoms_read = true;
                d.style_hint = hint;
                let nw = rows.first().map(|r| r.1.len()).unwrap_or(7);
                if nw != 7 && nw != 10 {
                    return Err(err(rows[0].0, "Incorrect atom format in data file".into()));
                }
                d.has_image_flags = nw == 10;
                for (ln, w) in rows {
                    if w.len() != nw {
                        return Err(err(ln, "Incorrect atom format in data file".into()));
                    }
                    let id: i64 = num(w[0]).ok_or_else(|| err(ln, format!("Invalid atom ID '{}' in Atoms section of data file", w[0])))?;
                    // `AtomVec::data_atom`: ids run from 1 to MAXTAGINT, 2^31 - 1 in Debian's build (tagint is int).
                    if id <= 0 || id > i32::MAX as i64 {
                        return Err(err(ln, format!("Invalid atom ID in Atoms section of data file: {} is not in 1..{}", id, i32::MAX)));
                    }
                    let kind: usize = num(w[1]).ok_or_else(|| err(ln, format!("Invalid atom type '{}' in Atoms section of data file", w[1])))?;
                    if kind == 0 || kind > d.ntypes {
                        return Err(err(ln, format!("Invalid atom type {} in Atoms section of data file", kind)));
                    }
                    let fl = |k: usize| float(w[k]).filter(|v| v.is_finite()).ok_or_else(|| err(ln, format!("Expected floating point parameter instead of '{}' in input script or data file", w[k])));
                    let diameter = fl(2)?;
                    let density = fl(3)?;
                    if diameter < 0.0 {
                        return Err(err(ln, "Invalid diameter in Atoms section of data file".into()));
                    }
                    if density <= 0.0 {
                        return Err(err(ln, "Invalid density in Atoms section of data file".into()));
                    }
                    let x = [fl(4)?, fl(5)?, fl(6)?];
                    let mut image = [0i32; 3];
                    if nw == 10 {
                        for k in 0..3 {
                            image[k] = num(w[7 + k]).ok_or_else(|| err(ln, format!("Invalid image flag '{}' in data file", w[7 + k])))?;
                        }
                    }
                    d.atoms.push(AtomRow { id, kind, diameter, density, x, image, line: ln });
                }
            }
            _ => {
                for (ln, w) in rows {
                    if w.len() != 7 {
                        return Err(err(ln, "Incorrect velocity format in data file".into()));
                    }
                    let id: i64 = num(w[0]).ok_or_else(|| err(ln, format!("Invalid atom ID '{}' in Velocities section of data file", w[0])))?;
                    let fl = |k: usize| float(w[k]).filter(|v| v.is_finite()).ok_or_else(|| err(ln, format!("Expected floating point parameter instead of '{}' in input script or data file", w[k])));
                    d.velocities.push(VelocityRow { id, v: [fl(1)?, fl(2)?, fl(3)?], omega: [fl(4)?, fl(5)?, fl(6)?], line: ln });
                }
            }
        }
        // Next section keyword, if any.
        while i < lines.len() {
            let raw = lines[i];
            let body = raw.split('#').next().unwrap_or("").trim();
            if body.is_empty() {
                i += 1;
                continue;
            }
            let hint = raw.split_once('#').map(|(_, h)| h.trim().to_string()).filter(|h| !h.is_empty());
            section = Some((body.to_string(), hint, i + 1));
            i += 1;
            break;
        }
    }
    if d.atoms.len() != d.natoms {
        return Err(err(lines.len(), format!("Data file declares {} atoms but has {} in its Atoms section", d.natoms, d.atoms.len())));
    }
    let mut seen = std::collections::HashSet::new();
    for a in &d.atoms {
        if !seen.insert(a.id) {
            return Err(err(a.line, format!("Duplicate atom ID {} in data file", a.id)));
        }
    }
    Ok(d)
}
