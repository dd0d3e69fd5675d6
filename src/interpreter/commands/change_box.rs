//! `change_box group-ID x|y|z final|delta|scale|volume ... boundary x y z remap set units box|lattice`
//! (`src/change_box.cpp`): operations applied one after another, in the order given, to an orthogonal box.
//! `remap` moves the group's atoms with the box changed since the last `remap` or `set` (their fractional
//! coordinates kept); at the end every atom is wrapped back into the periodic box.

use crate::engine::domain::{Domain, Side};
use crate::engine::Vec3;
use crate::formats::cfmt;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

#[derive(Clone, Copy, Debug)]
enum Flavor {
    Final(f64, f64),
    Delta(f64, f64),
    Scale(f64),
}

#[derive(Clone, Copy, Debug)]
enum Op {
    /// A dimension's new extent, and the dimensions `volume` keeps the volume with (`vdim1`, `vdim2`).
    Xyz { dim: usize, flavor: Flavor, vdim: [Option<usize>; 2] },
    /// The three `boundary` words start at this word.
    Boundary(usize),
    Set,
    Remap,
    /// `xy|xz|yz final|delta value`: index 3..5 of `h` (yz, xz, xy), and whether the value is a delta.
    Tilt { h: usize, value: f64, delta: bool },
    Ortho,
    Triclinic,
}

/// What `ChangeBox::save_box_state` keeps: the box the next `remap` converts from.
struct Saved {
    lo: Vec3,
    prd: Vec3,
    /// A tilted box's inverse edge matrix (`h_inv`), `None` for an orthogonal one.
    h_inv: Option<[f64; 6]>,
}

fn saved(d: &Domain) -> Saved {
    Saved { lo: d.lo, prd: d.prd(), h_inv: d.triclinic.then(|| d.h_inv()) }
}

fn box_line(d: &Domain) -> String {
    print_box("  ", d)
}

/// `Domain::print_box`: the box after `prefix`, orthogonal or triclinic, tilts in LAMMPS's order xy xz yz.
pub fn print_box(prefix: &str, d: &Domain) -> String {
    // {fmt}'s `{:.8}` keeps trailing zeros, like C's %#.8g.
    let g = |v: f64| cfmt::format_f64("%#.8g", v).unwrap_or_else(|_| v.to_string());
    let corners = format!("({} {} {}) to ({} {} {})", g(d.lo[0]), g(d.lo[1]), g(d.lo[2]), g(d.hi[0]), g(d.hi[1]), g(d.hi[2]));
    if d.triclinic {
        format!("{prefix}triclinic box = {corners} with tilt ({} {} {})\n", g(d.xy), g(d.xz), g(d.yz))
    } else {
        format!("{prefix}orthogonal box = {corners}\n")
    }
}

/// `Domain::set_initial_box`'s check, then its padding of shrink-wrapped sides.
fn initial_box(d: &mut Domain) -> Result<(), DeckError> {
    if (0..3).any(|k| d.lo[k] >= d.hi[k]) {
        return Err(DeckError::illegal("Box bounds are invalid or missing").at_word(0));
    }
    d.set_initial_box();
    Ok(())
}

pub fn change_box(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Change_box command before simulation box is defined").at_word(0));
    }
    if a.len() < 3 {
        return Err(a.illegal(a.len()));
    }
    it.console.message("Changing box ...\n");
    let groupbit = {
        let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
        sys.group_bit(a.word(1)).ok_or_else(|| DeckError::illegal("Could not find change_box group ID").at_word(1))?
    };
    let mut ops: Vec<Op> = Vec::new();
    let mut i = 2;
    while i < a.len() {
        match a.word(i) {
            w @ ("x" | "y" | "z") => {
                let dim = match w {
                    "x" => 0,
                    "y" => 1,
                    _ => 2,
                };
                if !a.has(i + 1) {
                    return Err(a.illegal(i));
                }
                let need = |n: usize| if a.has(i + n - 1) { Ok(()) } else { Err(a.illegal(a.len())) };
                match a.word(i + 1) {
                    "final" => {
                        need(4)?;
                        ops.push(Op::Xyz { dim, flavor: Flavor::Final(a.num(i + 2)?, a.num(i + 3)?), vdim: [None; 2] });
                        i += 4;
                    }
                    "delta" => {
                        need(4)?;
                        ops.push(Op::Xyz { dim, flavor: Flavor::Delta(a.num(i + 2)?, a.num(i + 3)?), vdim: [None; 2] });
                        i += 4;
                    }
                    "scale" => {
                        need(3)?;
                        ops.push(Op::Xyz { dim, flavor: Flavor::Scale(a.num(i + 2)?), vdim: [None; 2] });
                        i += 3;
                    }
                    "volume" => {
                        // Attaches this dimension to the previous x/y/z operation, which keeps the volume with it.
                        let bad = || DeckError::illegal("Change_box volume used incorrectly").at_word(i);
                        let Some(Op::Xyz { dim: prev, vdim, .. }) = ops.last_mut() else { return Err(bad()) };
                        if *prev == dim || vdim[1].is_some() {
                            return Err(bad());
                        }
                        if vdim[0].is_some() {
                            vdim[1] = Some(dim);
                        } else {
                            vdim[0] = Some(dim);
                        }
                        i += 2;
                    }
                    _ => return Err(a.illegal(i + 1)),
                }
            }
            w @ ("xy" | "xz" | "yz") => {
                if !a.has(i + 1) {
                    return Err(a.illegal(a.len()));
                }
                let h = match w {
                    "yz" => 3,
                    "xz" => 4,
                    _ => 5,
                };
                let dimension = it.sys.as_ref().map_or(3, |s| s.domain.dimension);
                if dimension == 2 && h != 5 {
                    return Err(DeckError::illegal("Cannot change_box in xz or yz for 2d simulation").at_word(i));
                }
                let delta = match a.word(i + 1) {
                    "final" => false,
                    "delta" => true,
                    _ => return Err(a.illegal(i + 1)),
                };
                if !a.has(i + 2) {
                    return Err(a.illegal(a.len()));
                }
                ops.push(Op::Tilt { h, value: a.num(i + 2)?, delta });
                i += 3;
            }
            "boundary" => {
                if !a.has(i + 3) {
                    return Err(a.illegal(a.len()));
                }
                ops.push(Op::Boundary(i + 1));
                i += 4;
            }
            w @ ("ortho" | "triclinic") => {
                if !it.dumps.is_empty() {
                    return Err(DeckError::illegal("Cannot change box ortho/triclinic with dumps defined").at_word(i));
                }
                ops.push(if w == "ortho" { Op::Ortho } else { Op::Triclinic });
                i += 1;
            }
            "set" => {
                ops.push(Op::Set);
                i += 1;
            }
            "remap" => {
                ops.push(Op::Remap);
                i += 1;
            }
            _ => break,
        }
    }
    if ops.is_empty() {
        return Err(a.illegal(i));
    }
    let mut lattice = true;
    while i < a.len() {
        match (a.word(i), a.word(i + 1)) {
            ("units", "box") if a.has(i + 1) => lattice = false,
            ("units", "lattice") if a.has(i + 1) => lattice = true,
            _ => return Err(a.illegal(i)),
        }
        i += 2;
    }
    // LAMMPS 29Sep2021 tests the operations' style against FINAL and DELTA (an enum of flavors), which every
    // x/y/z operation passes: any of them turns the lattice scaling on. Only final and delta read it.
    let scale = if lattice && ops.iter().any(|o| matches!(o, Op::Xyz { .. } | Op::Tilt { .. })) { it.lattice.spacing } else { [1.0; 3] };
    // Only moving atoms is refused after a restart with per-atom fix state; ortho and triclinic move none.
    // The box lines and warnings in the order LAMMPS prints them: Ok a box line, Err a warning.
    let mut said: Vec<Result<String, &str>> = Vec::new();
    {
        let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
        // First the atoms into the current box and the box shrink-wrapped around them (a tilted box in
        // fractional coordinates, the round trip changing their last bits as in LAMMPS).
        sys.domain.wrap_between_runs(&mut sys.atoms);
        let mut from = saved(&sys.domain);
        for op in &ops {
            let d = &mut sys.domain;
            match *op {
                Op::Xyz { dim, flavor, vdim } => {
                    let p = d.prd();
                    let volume = p[0] * p[1] * p[2];
                    match flavor {
                        Flavor::Final(lo, hi) => {
                            d.lo[dim] = scale[dim] * lo;
                            d.hi[dim] = scale[dim] * hi;
                        }
                        Flavor::Delta(lo, hi) => {
                            d.lo[dim] += scale[dim] * lo;
                            d.hi[dim] += scale[dim] * hi;
                        }
                        Flavor::Scale(s) => {
                            let mid = 0.5 * (d.lo[dim] + d.hi[dim]);
                            let delta = d.lo[dim] - mid;
                            d.lo[dim] = mid + s * delta;
                            let delta = d.hi[dim] - mid;
                            d.hi[dim] = mid + s * delta;
                        }
                    }
                    if let Some(d1) = vdim[0] {
                        volume_preserve(d, d1, vdim[1], volume)?;
                    }
                    initial_box(d)?;
                    said.push(Ok(box_line(d)));
                }
                Op::Boundary(w) => {
                    let was: [bool; 3] = std::array::from_fn(|k| d.periodic(k));
                    let mut b = d.boundary;
                    for k in 0..3 {
                        let c: Vec<char> = a.word(w + k).chars().collect();
                        let (lo, hi) = match c.len() {
                            0 => return Err(a.illegal(w + k)),
                            1 => (c[0], c[0]),
                            _ => (c[0], c[1]),
                        };
                        let (Some(l), Some(h)) = (Side::from_letter(lo), Side::from_letter(hi)) else { return Err(a.illegal(w + k)) };
                        b[k] = [l, h];
                    }
                    for (k, s) in b.iter().enumerate() {
                        if (s[0] == Side::Periodic) != (s[1] == Side::Periodic) {
                            return Err(DeckError::illegal("Both sides of boundary must be periodic").at_word(w + k));
                        }
                    }
                    d.boundary = b;
                    // Domain::set_boundary: image flags of a dimension that stopped being periodic are zeroed.
                    let lost: Vec<usize> = (0..3).filter(|&k| was[k] && !d.periodic(k)).collect();
                    if !lost.is_empty() {
                        let mut reset = false;
                        for img in sys.atoms.image.iter_mut() {
                            for &k in &lost {
                                reset |= img[k] != 0;
                                img[k] = 0;
                            }
                        }
                        if reset {
                            said.push(Err("Resetting image flags for non-periodic dimensions"));
                        }
                    }
                    initial_box(&mut sys.domain)?;
                }
                Op::Tilt { h, value, delta } => {
                    if !d.triclinic {
                        return Err(DeckError::illegal("Cannot change box tilt factors for orthogonal box").at_word(0));
                    }
                    // yz takes the y lattice spacing, xz and xy the x one.
                    let v = if h == 3 { scale[1] * value } else { scale[0] * value };
                    let t = match h {
                        3 => &mut d.yz,
                        4 => &mut d.xz,
                        _ => &mut d.xy,
                    };
                    if delta {
                        *t += v;
                    } else {
                        *t = v;
                    }
                    initial_box(d)?;
                    said.push(Ok(box_line(d)));
                }
                Op::Ortho => {
                    if d.xy != 0.0 || d.yz != 0.0 || d.xz != 0.0 {
                        return Err(DeckError::illegal("Cannot change box to orthogonal when tilt is non-zero").at_word(0));
                    }
                    d.triclinic = false;
                    initial_box(d)?;
                    said.push(Ok(box_line(d)));
                }
                Op::Triclinic => {
                    if d.shrink_wraps() {
                        return Err(DeckError::unsupported("a triclinic box with shrink-wrapped boundaries").at_word(0).with_help("sablier's tilted boxes have p or f sides"));
                    }
                    d.triclinic = true;
                    initial_box(d)?;
                    said.push(Ok(box_line(d)));
                }
                Op::Set => from = saved(d),
                Op::Remap => {
                    // Domain::x2lamda with the saved box's lo and inverse lengths, then lamda2x in the current box.
                    let inv = Vec3::new(1.0 / from.prd[0], 1.0 / from.prd[1], 1.0 / from.prd[2]);
                    for (x, &m) in sys.atoms.x.iter_mut().zip(&sys.atoms.mask) {
                        if m & groupbit != 0 {
                            let d = x.clone_owned() - from.lo;
                            let l = match from.h_inv {
                                Some(hi) => Vec3::new(hi[0] * d[0] + hi[5] * d[1] + hi[4] * d[2], hi[1] * d[1] + hi[3] * d[2], hi[2] * d[2]),
                                None => Vec3::new(inv[0] * (x[0] - from.lo[0]), inv[1] * (x[1] - from.lo[1]), inv[2] * (x[2] - from.lo[2])),
                            };
                            *x = sys.domain.lamda2x(&l);
                        }
                    }
                    from = saved(&sys.domain);
                }
            }
        }
        if sys.domain.shrink_wraps() {
            sys.domain.reset_box(&sys.atoms);
        }
        // Every operation but ortho and triclinic may move atoms out of the box: all of them are wrapped back
        // (Domain::remap, not pbc, as the box may have moved far), then shrink-wrapped. Atoms outside a fixed side
        // stay until the next run's exchange drops them (on one process LAMMPS's Irregular keeps them). With only
        // ortho and triclinic LAMMPS returns before (`move_atoms`), so the atoms keep their bits.
        let moves = !ops.iter().all(|o| matches!(o, Op::Ortho | Op::Triclinic));
        let d = sys.domain.clone();
        for (x, img) in sys.atoms.x.iter_mut().zip(sys.atoms.image.iter_mut()).filter(|_| moves) {
            d.remap(x, img);
        }
        if moves {
            sys.domain.reset_box(&sys.atoms);
        }
        // The migration of a tilted box's atoms, in fractional coordinates and back.
        if moves && d.triclinic {
            d.to_lamda(&mut sys.atoms);
            d.from_lamda(&mut sys.atoms);
        }
    }
    for s in said {
        match s {
            Ok(line) => it.console.message(&line),
            Err(w) => it.warn(w),
        }
    }
    Ok(())
}

/// `ChangeBox::volume_preserve`: the dimensions `d1` (and `d2`) take the length that restores `oldvol`.
fn volume_preserve(d: &mut Domain, d1: usize, d2: Option<usize>, oldvol: f64) -> Result<(), DeckError> {
    // LAMMPS pads the shrink-wrapped sides here once, and again after the operation.
    initial_box(d)?;
    let mut newvol = d.hi[0] - d.lo[0];
    newvol *= d.hi[1] - d.lo[1];
    newvol *= d.hi[2] - d.lo[2];
    let scale = oldvol / newvol;
    let f = match d2 {
        None => scale,
        Some(_) => scale.sqrt(),
    };
    for k in std::iter::once(d1).chain(d2) {
        let mid = 0.5 * (d.lo[k] + d.hi[k]);
        let delta = d.lo[k] - mid;
        d.lo[k] = mid + f * delta;
        let delta = d.hi[k] - mid;
        d.hi[k] = mid + f * delta;
    }
    Ok(())
}
