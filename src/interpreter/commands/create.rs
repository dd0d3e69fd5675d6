//! Building a system without a data file: create_box, lattice, create_atoms, delete_atoms
//! (`src/create_box.cpp`, `lattice.cpp`, `create_atoms.cpp`, `delete_atoms.cpp`). The geometry lives in
//! `engine::lattice` and `engine::create_atoms`; this module reads the words, adds the atoms with
//! LAMMPS's defaults and IDs, and says what a questionable request will do.

use crate::engine::atoms::Atoms;
use crate::engine::create_atoms as place;
use crate::engine::domain::Domain;
use crate::engine::lattice::{Lattice, LatticeSpec, LatticeStyle};
use crate::engine::system::System;
use crate::engine::Vec3;
use crate::formats::cfmt;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

fn find_region(it: &mut Interpreter, a: &Args, i: usize, msg: &str) -> Result<usize, DeckError> {
    it.pose_region(a.word(i)).map_err(|e| e.at_word(i))?;
    it.regions.iter().position(|r| r.id == a.word(i)).ok_or_else(|| {
        let help = crate::interpreter::error::did_you_mean(a.word(i), it.regions.iter().map(|r| r.id.as_str())).unwrap_or_else(|| "define it with `region` first".into());
        DeckError::illegal(msg).at_word(i).with_help(help)
    })
}

/// `create_box N region-ID`: an empty box with N atom types, bounded by the region's extent.
pub fn create_box(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    if it.sys.is_some() {
        return Err(DeckError::illegal("Cannot create_box after simulation box is defined").at_word(0));
    }
    let ntypes = a.int(1)?;
    if ntypes < 1 {
        return Err(DeckError::illegal("Illegal create_box command").at_word(1).with_help("the number of atom types must be at least 1"));
    }
    let k = find_region(it, a, 2, "Create_box region ID does not exist")?;
    if a.len() > 3 {
        return Err(DeckError::unsupported(format!("create_box keyword {}", a.word(3))).at_word(3).with_help("sablier's atom_style sphere has no bonds, angles or extra per-atom storage"));
    }
    // A prism makes a triclinic box of its own bounds and tilts; any other region gives its bounding box.
    let prism = match &it.regions[k].shape {
        crate::engine::region::Shape::Prism(p) => Some(p.clone()),
        _ => None,
    };
    // A `side out` prism has no bounding box either (`RegPrism`'s bboxflag), which create_box checks first.
    let extent = match &prism {
        Some(p) if it.regions[k].interior => Some((p.lo, p.hi)),
        Some(_) => None,
        None => it.regions[k].extent(),
    };
    let Some((lo, hi)) = extent else {
        return Err(DeckError::illegal("Create_box region does not support a bounding box").at_word(2).with_help("a `side out` region has no bounding box; use a side in block"));
    };
    for d in 0..3 {
        if !(lo[d] < hi[d]) || lo[d].abs() >= 1.0e20 || hi[d].abs() >= 1.0e20 {
            return Err(DeckError::illegal("Box bounds are invalid or missing")
                .at_word(2)
                .with_help(format!("region {} spans {} .. {} along {}: a box needs finite bounds with lo < hi", a.word(2), cfmt::g(lo[d], 8), cfmt::g(hi[d], 8), ["x", "y", "z"][d])));
        }
    }
    if it.atom_style.is_none() {
        it.advise_at(0, "no atom_style before create_box: LAMMPS would use atom_style atomic and fail on this granular deck; assuming sphere");
    }
    let mut domain = Domain::new(it.boundary, lo, hi);
    if let Some(p) = &prism {
        if domain.shrink_wraps() {
            return Err(DeckError::unsupported("a triclinic box with shrink-wrapped boundaries").at_word(2).with_help("sablier's tilted boxes have p or f sides"));
        }
        (domain.triclinic, domain.xy, domain.xz, domain.yz) = (true, p.xy, p.xz, p.yz);
    }
    super::setup::two_d_box(it, &mut domain, 0)?;
    it.console.message(&format!("{}  1 by 1 by 1 MPI processor grid\n", super::change_box::print_box("Created ", &domain)));
    let mut sys = System::new(it.units, Atoms::default(), domain, ntypes as usize);
    sys.sort = it.sort.clone();
    sys.natoms_read = 0;
    it.sys = Some(sys);
    super::setup::apply_pending(it);
    Ok(())
}

/// Lattice styles `lattice` takes (`sablier list`): sq, sq2 and hex in 2-d, custom in both, the others in 3-d.
pub const LATTICE_STYLES: &[&str] = &["none", "sc", "bcc", "fcc", "hcp", "diamond", "sq", "sq2", "hex", "custom"];

/// `lattice style scale [origin x y z] [orient dim i j k] [spacing dx dy dz] [a1|a2|a3 x y z] [basis x y z]`.
pub fn lattice(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    let Some(style) = LatticeStyle::from_name(a.word(1)) else {
        return Err(a.illegal(1).with_help("lattice styles: none sc bcc fcc hcp diamond sq sq2 hex custom"));
    };
    // LAMMPS checks the style against the dimension before it reads the scale.
    incompatible_lattice(style, it.dimension, 1)?;
    let scale = a.num(2)?;
    if style == LatticeStyle::None {
        if a.len() > 3 {
            return Err(a.illegal(3));
        }
        it.lattice = Lattice::none(scale);
        return Ok(());
    }
    if scale <= 0.0 {
        return Err(a.illegal(2).with_help("the lattice scale must be positive"));
    }
    let mut spec = LatticeSpec::new(style, scale);
    let mut a_vec = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut custom_a = false;
    let triple = |i: usize| -> Result<[f64; 3], DeckError> { Ok([a.num(i)?, a.num(i + 1)?, a.num(i + 2)?]) };
    let mut i = 3;
    while i < a.len() {
        match a.word(i) {
            "origin" => {
                let o = triple(i + 1)?;
                if let Some(k) = (0..3).find(|&k| !(0.0..1.0).contains(&o[k])) {
                    return Err(a.illegal(i + 1 + k).with_help("origin components are fractions of a cell, in [0,1)"));
                }
                spec.origin = o;
                i += 4;
            }
            "orient" => {
                let d = match a.word(i + 1) {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    _ => return Err(a.illegal(i + 1)),
                };
                for k in 0..3 {
                    spec.orient[d][k] = a.int(i + 2 + k)? as i32;
                }
                i += 5;
            }
            "spacing" => {
                spec.spacing = Some(triple(i + 1)?);
                i += 4;
            }
            w @ ("a1" | "a2" | "a3") => {
                if style != LatticeStyle::Custom {
                    return Err(DeckError::illegal("Invalid option in lattice command for non-custom style").at_word(i));
                }
                let k = (w.as_bytes()[1] - b'1') as usize;
                a_vec[k] = triple(i + 1)?;
                custom_a = true;
                i += 4;
            }
            "basis" => {
                if style != LatticeStyle::Custom {
                    return Err(DeckError::illegal("Invalid option in lattice command for non-custom style").at_word(i));
                }
                let b = triple(i + 1)?;
                if let Some(k) = (0..3).find(|&k| !(0.0..1.0).contains(&b[k])) {
                    return Err(a.illegal(i + 1 + k).with_help("basis coordinates are fractions of a cell, in [0,1)"));
                }
                spec.basis.push(b);
                i += 4;
            }
            "triclinic/general" => return Err(DeckError::unsupported("lattice triclinic/general").at_word(i)),
            _ => return Err(a.illegal(i)),
        }
    }
    if custom_a {
        spec.a = Some(a_vec);
    }
    if style == LatticeStyle::Custom && spec.basis.is_empty() {
        return Err(DeckError::illegal("No basis atoms in lattice").at_word(1).with_help("a custom lattice needs at least one `basis x y z`"));
    }
    let l = Lattice::new(&spec, it.units.name == "lj", it.dimension).map_err(|e| DeckError::illegal(e.to_string()).at_word(1))?;
    let g = |v: f64| cfmt::format_f64("%#.8g", v).unwrap_or_else(|_| v.to_string());
    it.console.message(&format!("Lattice spacing in x,y,z = {} {} {}\n", g(l.spacing[0]), g(l.spacing[1]), g(l.spacing[2])));
    it.lattice = l;
    Ok(())
}

/// LAMMPS's refusal of a 3-D lattice style in a 2-D simulation and of a 2-D one in 3-D (`Lattice::Lattice`,
/// and again `CreateAtoms::command`, for a lattice defined before `dimension` changed... which cannot happen
/// after the box exists, but costs nothing to mirror).
fn incompatible_lattice(style: LatticeStyle, dimension: usize, at: usize) -> Result<(), DeckError> {
    match style.dimension() {
        Some(d) if d != dimension => {
            let help = if d == 2 { "sq, sq2 and hex are 2d lattices: use `dimension 2` before the box" } else { "sc, bcc, fcc, hcp and diamond are 3d lattices: a 2d deck uses sq, sq2, hex or custom" };
            Err(DeckError::illegal("Lattice style incompatible with simulation dimension").at_word(at).with_help(help))
        }
        _ => Ok(()),
    }
}

/// `create_atoms type box|region ID|single x y z|random N seed region-ID [basis i t] [units box|lattice] [remap yes|no]`.
pub fn create_atoms(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Create_atoms command before simulation box is defined").at_word(0).with_help("use `create_box` (or `read_data`) first"));
    }
    incompatible_lattice(it.lattice.style, it.dimension, 0)?;
    a.require(3)?;
    let ntype = a.int(1)?;
    enum Style {
        Lattice(Option<usize>),
        Single(Vec3),
        Random { n: usize, seed: i32, region: Option<usize> },
    }
    let (style, mut i) = match a.word(2) {
        "box" => (Style::Lattice(None), 3),
        "region" => {
            a.require(4)?;
            (Style::Lattice(Some(find_region(it, a, 3, "Create_atoms region ID does not exist")?)), 4)
        }
        "single" => {
            a.require(6)?;
            (Style::Single(Vec3::new(a.num(3)?, a.num(4)?, a.num(5)?)), 6)
        }
        "random" => {
            a.require(6)?;
            let n = a.int(3)?;
            let seed = a.int(4)?;
            // N is an int in LAMMPS (`utils::inumeric`): 10^12 is its "Illegal create_atoms command".
            if n < 0 || n > i32::MAX as i64 || seed <= 0 || seed > i32::MAX as i64 {
                return Err(a.illegal(if n < 0 || n > i32::MAX as i64 { 3 } else { 4 }).with_help("create_atoms random needs N in 0..2147483647 and a seed in 1..2147483647"));
            }
            let region = if a.word(5) == "NULL" { None } else { Some(find_region(it, a, 5, "Create_atoms region ID does not exist")?) };
            (Style::Random { n: n as usize, seed: seed as i32, region }, 6)
        }
        _ => return Err(a.illegal(2).with_help("create_atoms styles: box, region, single, random")),
    };
    let nbasis = it.lattice.basis.len();
    let mut basistype = vec![ntype; nbasis];
    let mut scale_lattice = true;
    let mut remap = false;
    let (mut overlap, mut overlap_at, mut maxtry) = (None::<f64>, 0usize, 10u64);
    while i < a.len() {
        match a.word(i) {
            "basis" => {
                let ib = a.int(i + 1)?;
                let t = a.int(i + 2)?;
                let ntypes = it.sys.as_ref().map(|s| s.ntypes).unwrap_or(0) as i64;
                if ib < 1 || ib as usize > nbasis || t < 1 || t > ntypes {
                    return Err(DeckError::illegal("Invalid basis setting in create_atoms command").at_word(i + 1));
                }
                basistype[ib as usize - 1] = t;
                i += 3;
            }
            "units" => {
                scale_lattice = match a.word(i + 1) {
                    "box" => false,
                    "lattice" => true,
                    _ => return Err(a.illegal(i + 1)),
                };
                i += 2;
            }
            "remap" => {
                remap = a.yes_no(i + 1)?;
                i += 2;
            }
            // Current LAMMPS's keywords for `random` (not in the 29Sep2021 oracle, which rejects them).
            "overlap" if matches!(style, Style::Random { .. }) => {
                let d = a.num(i + 1)?;
                if d <= 0.0 {
                    return Err(a.illegal(i + 1).with_help("overlap needs a positive distance"));
                }
                overlap = Some(d);
                overlap_at = i;
                i += 2;
            }
            "maxtry" if matches!(style, Style::Random { .. }) => {
                let m = a.int(i + 1)?;
                if m <= 0 {
                    return Err(a.illegal(i + 1).with_help("maxtry needs a positive number of attempts"));
                }
                maxtry = m as u64;
                i += 2;
            }
            "overlap" | "maxtry" => return Err(a.illegal(i).with_help("overlap and maxtry apply to create_atoms random only")),
            "mol" | "var" | "set" | "rotate" | "ratio" | "subset" => return Err(DeckError::unsupported(format!("create_atoms keyword {}", a.word(i))).at_word(i)),
            _ => return Err(a.illegal(i)),
        }
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    if ntype < 1 || ntype as usize > sys.ntypes {
        return Err(DeckError::illegal("Invalid atom type in create_atoms command").at_word(1).with_help(format!("create_box declared atom types 1..{}", sys.ntypes)));
    }
    let domain = sys.domain.clone();
    let mut sites: Vec<(Vec3, usize)> = Vec::new();
    match &style {
        Style::Lattice(region) => {
            if nbasis == 0 {
                return Err(DeckError::illegal("Cannot create atoms with undefined lattice").at_word(2).with_help("define a lattice (e.g. `lattice sc 1.0`) before create_atoms box/region"));
            }
            if place::lattice_cells(&it.lattice, &domain) > 5.0e8 {
                return Err(DeckError::illegal("Create_atoms lattice size overflow on 1 or more procs").at_word(2).with_help("the lattice is far too fine for this box"));
            }
            let r = region.map(|k| &it.regions[k]);
            sites = place::lattice_sites(&it.lattice, r, &domain).map_err(|e| DeckError::runtime(e.to_string()).at_word(2).with_help(memory_help(e.bytes)))?;
        }
        Style::Single(x) => {
            let mut x = *x;
            if scale_lattice {
                for k in 0..3 {
                    x[k] *= it.lattice.spacing[k];
                }
            }
            if remap && domain.triclinic {
                domain.remap(&mut x, &mut [0; 3]);
            } else if remap {
                for k in 0..3 {
                    if domain.periodic(k) {
                        let p = domain.hi[k] - domain.lo[k];
                        while x[k] < domain.lo[k] {
                            x[k] += p;
                        }
                        while x[k] >= domain.hi[k] {
                            x[k] -= p;
                        }
                    }
                }
            }
            match place::single_site(x, &domain, remap) {
                Some(x) => sites.push((x, 0)),
                None => it.advise_at(3, format!("create_atoms single: the point ({}, {}, {}) is outside the box: no atom created", cfmt::g(x[0], 8), cfmt::g(x[1], 8), cfmt::g(x[2], 8))),
            }
        }
        Style::Random { n, seed, region } => {
            let r = region.map(|k| &it.regions[k]);
            // The overlap distance is a length like the others: lattice units unless `units box`.
            let d = overlap.map(|d| if scale_lattice { d * it.lattice.spacing[0] } else { d });
            let existing = &it.sys.as_ref().ok_or_else(|| a.illegal(0))?.atoms.x;
            let (pts, skipped) = place::random_sites(*n, *seed, r, &domain, 1_000_000, d.map(|d| (d, maxtry, existing.as_slice())))
                .map_err(|e| match &e {
                    // The count asked for, not the region, is what cannot be had.
                    place::RandomSitesError::Alloc(a) => DeckError::runtime(e.to_string()).at_word(3).with_help(memory_help(a.bytes)),
                    _ => DeckError::illegal(e.to_string()).at_word(5),
                })?;
            if skipped > 0 {
                it.warn_at(overlap_at, format!("Only inserted {} particles out of {} (overlap {} after {} tries each)", n - skipped, n, cfmt::g(d.unwrap_or(0.0), 6), maxtry));
            }
            sites = pts.into_iter().map(|x| (x, 0)).collect();
        }
    }
    let created = sites.len();
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    let before = sys.atoms.len();
    let mut next_tag = sys.atoms.tag.iter().copied().max().unwrap_or(0) + 1;
    let basis_types = basistype.clone();
    for (x, m) in &sites {
        let t = if matches!(style, Style::Lattice(_)) { basis_types[*m] } else { ntype };
        // AtomVecSphere::create_atom_post: diameter 1, density 1.
        sys.atoms.push(next_tag, t as usize, *x, 0.5, 4.0 * std::f64::consts::PI / 3.0 * 0.5 * 0.5 * 0.5, [0, 0, 0]);
        next_tag += 1;
    }
    sys.natoms_read = sys.atoms.len();
    // LAMMPS's own verdict (`FixMove::set_arrays`): a fix move variable cannot take atoms after its step.
    sys.atoms_appended(before).map_err(|e| DeckError::runtime(e.to_string()).lammps_too())?;
    let units = if scale_lattice { "lattice" } else { "box" };
    let used = super::change_box::print_box(&format!("  using {} units in ", units), &sys.domain);
    let (lo, hi) = (sys.domain.lo, sys.domain.hi);
    it.console.message(&format!("Created {} atoms\n{}  create_atoms CPU = 0.000 seconds\n", created, used));
    it.atoms_changed = true;
    if created == 0 {
        let why = match &style {
            Style::Lattice(Some(k)) => match it.regions[*k].extent() {
                Some((rlo, rhi)) if (0..3).any(|d| rhi[d] < lo[d] || rlo[d] > hi[d]) => format!("region {} lies outside the box", it.regions[*k].id),
                _ => format!("no lattice site falls inside region {} and the box", it.regions[*k].id),
            },
            _ => "no site falls inside the box".to_string(),
        };
        it.advise_at(2, format!("create_atoms created no atom: {}", why));
    }
    if let Style::Lattice(_) = style {
        warn_periodic_misfit(it, &sites);
    }
    Ok(())
}

/// What a refused count would have needed, against what the machine has.
fn memory_help(bytes: u128) -> String {
    let have = crate::engine::alloc::available_bytes().map_or_else(|| "an unknown amount".to_string(), |b| format!("{b} bytes"));
    format!("these atoms need {bytes} bytes at least ({} per atom for its arrays, and its site while they are placed); this machine has {have} available", crate::engine::atoms::Atoms::BYTES_PER_ATOM)
}

/// A lattice whose period does not divide a periodic box length puts the sites next to the upper
/// boundary closer to the images of the first sites than the lattice spacing: those atoms start
/// overlapping across the boundary. LAMMPS creates them silently; we say so.
fn warn_periodic_misfit(it: &mut Interpreter, sites: &[(Vec3, usize)]) {
    let Some(sys) = it.sys.as_ref() else { return };
    let d = &sys.domain;
    let nn = it.lattice.nearest_site_distance();
    if !nn.is_finite() || sites.is_empty() {
        return;
    }
    let mut messages = Vec::new();
    // A 2-d box is never imaged along z (its one layer of sites has no neighbours there), and its z extent may well
    // be thinner than the lattice: pairing every site with every other across z would cost n^2 for nothing.
    let axes = if d.dimension == 2 { 2 } else { 3 };
    for k in 0..axes {
        if !d.periodic(k) {
            continue;
        }
        let p = d.hi[k] - d.lo[k];
        let near_lo: Vec<&Vec3> = sites.iter().map(|(x, _)| x).filter(|x| x[k] - d.lo[k] < nn).collect();
        let near_hi: Vec<&Vec3> = sites.iter().map(|(x, _)| x).filter(|x| d.hi[k] - x[k] < nn).collect();
        let mut best = f64::INFINITY;
        for a in &near_hi {
            for b in &near_lo {
                let mut dx = *b - *a;
                dx[k] += p;
                for j in 0..axes {
                    if j != k && d.periodic(j) {
                        let pj = d.hi[j] - d.lo[j];
                        dx[j] -= pj * (dx[j] / pj).round();
                    }
                }
                best = best.min(dx.norm());
            }
        }
        if best < nn * (1.0 - 1e-6) {
            messages.push(format!(
                "along {} the lattice does not fit the periodic box (length {}): sites across the boundary are {} apart, closer than the lattice's own {}; atoms created there overlap their periodic neighbours",
                ["x", "y", "z"][k],
                cfmt::g(p, 8),
                cfmt::g(best, 6),
                cfmt::g(nn, 6)
            ));
        }
    }
    for m in messages {
        it.advise_at(0, format!("create_atoms: {}", m));
    }
}

/// `delete_atoms overlap cutoff group1 group2`: the atoms to delete, with LAMMPS's checks of the
/// cutoff against the neighbor cutoff a granular pair style gives (the sum of the two largest
/// radii per type pair, plus the skin).
fn overlap(it: &mut Interpreter, a: &Args) -> Result<Vec<bool>, DeckError> {
    a.require(5)?;
    let cut = a.num(2)?;
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let mut bits = [0u32; 2];
    for (b, k) in bits.iter_mut().zip([3, 4]) {
        *b = sys.group_bit(a.word(k)).ok_or_else(|| DeckError::illegal("Could not find delete_atoms group ID").at_word(k))?;
    }
    if it.pair_style.is_none() {
        return Err(DeckError::illegal("Delete_atoms requires a pair style be defined").at_word(1).with_help("put `pair_style` and `pair_coeff` before `delete_atoms overlap`"));
    }
    // Largest radius per type, as the granular pair styles' `init_one` sees them.
    let mut maxrad = vec![0.0f64; sys.ntypes + 1];
    for (k, &t) in sys.atoms.kind.iter().enumerate() {
        if t < maxrad.len() {
            maxrad[t] = maxrad[t].max(sys.atoms.radius[k]);
        }
    }
    let per_type = &maxrad[1..];
    let skin = sys.neighbor.settings.skin;
    let big = per_type.iter().cloned().fold(0.0, f64::max);
    let small = per_type.iter().cloned().fold(f64::INFINITY, f64::min);
    if cut > 2.0 * big + skin {
        return Err(DeckError::illegal("Delete_atoms cutoff > max neighbor cutoff").at_word(2).with_help(format!("the neighbor cutoff is {} (twice the largest radius plus the skin)", cfmt::g(2.0 * big + skin, 6))));
    }
    let doomed = crate::engine::overlap::condemned(&sys.atoms, &sys.domain, cut, bits[0], bits[1]);
    it.console.message("System init for delete_atoms ...\n");
    if cut > 2.0 * small + skin {
        it.warn_at(2, "Delete_atoms cutoff > minimum neighbor cutoff");
    }
    Ok(doomed)
}

/// `delete_atoms group ID | region ID | overlap cutoff group1 group2 [compress yes|no]`
/// (porosity and variable are not implemented).
pub fn delete_atoms(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Delete_atoms command before simulation box is defined").at_word(0));
    }
    a.require(3)?;
    if a.word(1) == "region" {
        it.pose_region(a.word(2)).map_err(|e| e.at_word(2))?;
    }
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    let n = sys.atoms.len();
    let doomed: Vec<bool> = match a.word(1) {
        "group" => {
            let bit = sys.group_bit(a.word(2)).ok_or_else(|| DeckError::illegal("Could not find delete_atoms group ID").at_word(2))?;
            (0..n).map(|i| sys.atoms.mask[i] & bit != 0).collect()
        }
        "region" => {
            let k = it.regions.iter().position(|r| r.id == a.word(2)).ok_or_else(|| DeckError::illegal("Could not find delete_atoms region ID").at_word(2))?;
            let r = &it.regions[k];
            (0..n).map(|i| r.matches(&sys.atoms.x[i])).collect()
        }
        "overlap" => {
            // LAMMPS's delete_atoms overlap runs lmp->init() to build its list.
            crate::interpreter::run::thermo_init(it);
            overlap(it, a)?
        }
        "porosity" | "variable" => return Err(DeckError::unsupported(format!("delete_atoms {}", a.word(1))).at_word(1)),
        _ => return Err(a.illegal(1)),
    };
    let mut compress = true;
    let mut i = if a.word(1) == "overlap" { 5 } else { 3 };
    while i < a.len() {
        match a.word(i) {
            "compress" => {
                compress = a.yes_no(i + 1)?;
                i += 2;
            }
            "bond" | "mol" => return Err(DeckError::unsupported(format!("delete_atoms keyword {}", a.word(i))).at_word(i)),
            _ => return Err(a.illegal(i)),
        }
    }
    // LAMMPS fills each hole with the last atom (`avec->copy(nlocal-1, i)`), which decides the new
    // storage order; we replay that on an index list and permute once.
    let mut order: Vec<usize> = (0..n).collect();
    let mut flags = doomed.clone();
    let mut len = n;
    let mut k = 0;
    while k < len {
        if flags[k] {
            order[k] = order[len - 1];
            flags[k] = flags[len - 1];
            len -= 1;
        } else {
            k += 1;
        }
    }
    order.truncate(len);
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    sys.reorder(&order);
    if compress {
        // `tag_extend` after zeroing every tag: IDs 1..N in storage order.
        let mut new_tag = rustc_hash::FxHashMap::default();
        for (j, t) in sys.atoms.tag.iter_mut().enumerate() {
            new_tag.insert(*t, j as i64 + 1);
            *t = j as i64 + 1;
        }
        // The contact history keeps the partners' old IDs, as LAMMPS's per-atom partner lists do.
        sys.neighbor.retag_stash(&new_tag);
    }
    sys.natoms_read = sys.atoms.len();
    let deleted = n - len;
    it.console.message(&format!("Deleted {} atoms, new total = {}\n", deleted, len));
    it.atoms_changed = true;
    Ok(())
}
