//! Box, atoms and neighbor settings: units, dimension, newton, boundary, atom_style,
//! atom_modify, comm_modify, processors, read_data, group, region, neighbor, neigh_modify,
//! timestep (`src/domain.cpp`, `read_data.cpp`, `group.cpp`, `region*.cpp`, `neighbor.cpp`).

use crate::engine::atoms::Atoms;
use crate::engine::domain::{Domain, Side};
use crate::engine::neighbor::{Collections, CommMulti};
use crate::engine::region::{Region, Shape};
use crate::engine::system::{System, Units};
use crate::engine::Vec3;
use crate::formats::{cfmt, data_file};
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

fn before_box(it: &Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_some() {
        return Err(DeckError::illegal(format!("{} command after simulation box is defined", capitalised(a.command()))).at_word(0));
    }
    Ok(())
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

pub fn units(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    before_box(it, a)?;
    it.units = match a.word(1) {
        "si" => Units::SI,
        "lj" => Units::LJ,
        "real" | "metal" | "cgs" | "electron" | "micro" | "nano" => {
            return Err(DeckError::unsupported(format!("units {}", a.word(1))).at_word(1).with_help("sablier supports units si and lj"))
        }
        _ => return Err(a.illegal(1)),
    };
    Ok(())
}

pub fn dimension(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    before_box(it, a)?;
    it.dimension = match a.word(1) {
        "3" => 3,
        "2" => 2,
        _ => return Err(a.illegal(1)),
    };
    Ok(())
}

/// A box of `dimension 2`: LAMMPS requires z periodic (`CreateBox::command`, `ReadData::command`), and its
/// Domain then never images along z.
pub fn two_d_box(it: &Interpreter, domain: &mut Domain, at: usize) -> Result<(), DeckError> {
    domain.dimension = it.dimension;
    if it.dimension == 2 && !domain.periodic(2) {
        return Err(DeckError::illegal("Cannot run 2d simulation with nonperiodic Z dimension").at_word(at).with_help("use `boundary ... ... p` for a 2d deck"));
    }
    // `Domain::set_initial_box`'s tilt checks; `box tilt small` is LAMMPS's default, so a large skew along a
    // periodic axis is an error.
    if it.dimension == 2 && (domain.xz != 0.0 || domain.yz != 0.0) {
        return Err(DeckError::illegal("Cannot skew triclinic box in z for 2d simulation").at_word(at));
    }
    let (p, l) = (domain.hi - domain.lo, domain.periodic(0));
    if domain.triclinic && (((domain.xy / p[0]).abs() > 0.5 || (domain.xz / p[0]).abs() > 0.5) && l || (domain.yz / p[1]).abs() > 0.5 && domain.periodic(1)) {
        return Err(DeckError::illegal("Triclinic box skew is too large").at_word(at).with_help("LAMMPS allows a tilt of at most half the box length along a periodic axis"));
    }
    Ok(())
}

pub fn newton(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if !(2..=3).contains(&a.len()) {
        return Err(a.illegal(1));
    }
    for i in 1..a.len() {
        if !matches!(a.word(i), "on" | "off") {
            return Err(a.illegal(i));
        }
    }
    // Pair: how the list holds pairs and where a ghost's force goes (`Neighbor::newton`); bond: nothing here
    // (no bonds), but LAMMPS refuses to change it once the box exists and read_restart reports it.
    let bond_off = a.word(a.len() - 1) == "off";
    if it.sys.is_some() && bond_off != it.plan.newton_bond_off {
        return Err(DeckError::illegal("Newton bond change after simulation box is defined").at_word(0));
    }
    it.plan.newton_pair_off = a.word(1) == "off";
    it.plan.newton_bond_off = bond_off;
    Ok(())
}

pub fn boundary(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 4 {
        return Err(a.illegal(a.len().min(4)));
    }
    before_box(it, a)?;
    let mut b = [[Side::Periodic; 2]; 3];
    for k in 0..3 {
        let w: Vec<char> = a.word(k + 1).chars().collect();
        let (lo, hi) = match w.len() {
            1 => (w[0], w[0]),
            2 => (w[0], w[1]),
            _ => return Err(a.illegal(k + 1)),
        };
        let (Some(l), Some(h)) = (Side::from_letter(lo), Side::from_letter(hi)) else { return Err(a.illegal(k + 1)) };
        if (l == Side::Periodic) != (h == Side::Periodic) {
            return Err(DeckError::illegal("Both sides of boundary must be periodic").at_word(k + 1));
        }
        b[k] = [l, h];
    }
    it.boundary = b;
    Ok(())
}

pub fn atom_style(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    before_box(it, a)?;
    if a.word(1) != "sphere" {
        return Err(DeckError::unsupported(format!("atom_style {}", a.word(1))).at_word(1).with_help("sablier is a granular engine: use atom_style sphere"));
    }
    if a.has(2) && a.word(2) != "0" {
        return Err(DeckError::unsupported("atom_style sphere with dynamic radius").at_word(2));
    }
    it.atom_style = Some("sphere".into());
    Ok(())
}

pub fn atom_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    let mut i = 1;
    while i < a.len() {
        match a.word(i) {
            // The atom map is how LAMMPS finds atoms by ID; we always have one, but atomfile variables ask for it.
            "map" if a.has(i + 1) => {
                if it.sys.is_some() {
                    return Err(DeckError::illegal("Atom_modify map command after simulation box is defined").at_word(i));
                }
                if !matches!(a.word(i + 1), "array" | "hash" | "yes") {
                    return Err(a.illegal(i + 1));
                }
                it.atom_map = true;
                i += 2
            }
            // `first all` is LAMMPS's default order; a named group changes the storage order, which we do not do.
            "first" if a.word(i + 1) == "all" => i += 2,
            "first" if a.has(i + 1) => return Err(DeckError::unsupported("atom_modify first with a group").at_word(i + 1)),
            "sort" if a.has(i + 2) => {
                let every = a.int(i + 1)?;
                let binsize = a.num(i + 2)?;
                if every < 0 || binsize < 0.0 {
                    return Err(a.illegal(i));
                }
                it.sort.every = every;
                it.sort.user_binsize = binsize;
                if let Some(sys) = it.sys.as_mut() {
                    sys.sort.every = every;
                    sys.sort.user_binsize = binsize;
                }
                i += 3
            }
            "id" if a.has(i + 1) => {
                if it.sys.is_some() {
                    return Err(DeckError::illegal("Atom_modify id command after simulation box is defined").at_word(i));
                }
                a.yes_no(i + 1)?;
                i += 2
            }
            _ => return Err(a.illegal(i)),
        }
    }
    Ok(())
}

pub fn comm_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    // One keyword is enough (`reduce/multi` takes no value).
    a.require(2)?;
    let mut i = 1;
    while i < a.len() {
        match a.word(i) {
            "vel" => {
                it.comm_vel = a.yes_no(i + 1)?;
                i += 2;
            }
            "cutoff" => {
                if it.pending_neigh().comm_multi.is_some() {
                    return Err(DeckError::illegal("Use cutoff/multi keyword to set cutoff in multi mode").at_word(i));
                }
                let c = a.num(i + 1)?;
                if c < 0.0 {
                    return Err(DeckError::illegal("Invalid cutoff in comm_modify command").at_word(i + 1));
                }
                let mut n = it.pending_neigh();
                n.ghost_cutoff = c;
                it.set_neigh(n);
                i += 2
            }
            // One process: `multi` changes no result, only which ghosts LAMMPS makes (the run summary's Nghost:
            // `engine::comm::ghost_count`).
            "mode" if a.word(i + 1) == "single" => {
                let mut n = it.pending_neigh();
                // LAMMPS forgets the ghost cutoff given in the other mode.
                if n.comm_multi.take().is_some() {
                    n.ghost_cutoff = 0.0;
                }
                it.set_neigh(n);
                i += 2
            }
            "mode" if a.word(i + 1) == "multi" => {
                let mut n = it.pending_neigh();
                if n.multi.is_none() {
                    return Err(DeckError::illegal("Cannot use comm mode 'multi' without 'multi' style neighbor lists").at_word(i + 1));
                }
                if n.comm_multi.is_none() {
                    n.ghost_cutoff = 0.0;
                    n.comm_multi = Some(CommMulti::default());
                }
                it.set_neigh(n);
                i += 2
            }
            "mode" if a.word(i + 1) == "multi/old" => return Err(DeckError::unsupported("comm_modify mode multi/old").at_word(i + 1)),
            "reduce/multi" => {
                let mut n = it.pending_neigh();
                let Some(m) = n.comm_multi.as_mut() else {
                    return Err(DeckError::illegal("Use reduce/multi in mode multi only").at_word(i));
                };
                m.reduce = true;
                it.set_neigh(n);
                i += 1
            }
            "cutoff/multi" => {
                let mut n = it.pending_neigh();
                if n.comm_multi.is_none() {
                    return Err(DeckError::illegal("Use cutoff keyword to set cutoff in single mode").at_word(i));
                }
                let Some(sys) = it.sys.as_ref() else {
                    return Err(DeckError::illegal("Cannot set cutoff/multi before simulation box is defined").at_word(i));
                };
                let ncollections = match &n.multi {
                    Some(Collections::ByType(None)) | None => sys.ntypes,
                    Some(Collections::ByType(Some(m))) => m.iter().skip(1).max().map_or(1, |&c| c + 1),
                    Some(Collections::Interval(b)) => b.len(),
                };
                a.require(i + 3)?;
                let (lo, hi) = a.bounds(i + 1, ncollections)?;
                let c = a.num(i + 2)?;
                // The largest widens LAMMPS's ghost cutoff (`cutghostuser`); a negative one is refused only afterwards.
                n.ghost_cutoff = n.ghost_cutoff.max(c);
                if c < 0.0 {
                    it.set_neigh(n);
                    return Err(DeckError::illegal("Invalid cutoff in comm_modify command").at_word(i + 2));
                }
                let m = n.comm_multi.get_or_insert_with(CommMulti::default);
                // Cutoffs given for another number of collections are forgotten (`Comm::modify_params`).
                if m.user.len() != ncollections {
                    m.user = vec![-1.0; ncollections];
                }
                m.user[lo - 1..hi].iter_mut().for_each(|u| *u = c);
                it.set_neigh(n);
                i += 3
            }
            // Another group must also be `atom_modify first`'s, which sablier refuses: LAMMPS's two errors.
            "group" if a.word(i + 1) == "all" => i += 2,
            "group" if a.has(i + 1) => {
                let known = it.sys.as_ref().is_some_and(|s| s.group_bit(a.word(i + 1)).is_some());
                let msg = if known { "Comm_modify group != atom_modify first group" } else { "Invalid group in comm_modify command" };
                return Err(DeckError::illegal(msg).at_word(i + 1));
            }
            _ => return Err(a.illegal(i)),
        }
    }
    Ok(())
}

/// `processors Px Py Pz [keyword args ...]` on one process (`Comm::set_processors`): the grid must allow one
/// process (an explicit product other than 1 is LAMMPS's error at once; an explicit count above 1 beside a `*`
/// fails when the box is made, reported here); the layout keywords change nothing on one process and are
/// checked as LAMMPS checks them; `file` (which writes the process map) and `grid custom` (which reads one) are
/// not supported.
pub fn processors(_it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(4)?;
    let mut grid = [0i64; 3];
    for i in 1..4 {
        if a.word(i) != "*" {
            grid[i - 1] = a.int(i)?;
            if grid[i - 1] < 0 {
                return Err(a.illegal(i));
            }
        }
    }
    let one_process = "sablier runs as one process: use 1 or * for every grid dimension";
    let p: i64 = grid.iter().product();
    if p != 0 && p != 1 {
        return Err(DeckError::illegal("Specified processors != physical processors").at_word(1).with_help(one_process));
    }
    if let Some(k) = (0..3).find(|&k| grid[k] > 1) {
        return Err(DeckError::illegal("Could not create 3d grid of processors").at_word(k + 1).with_help(format!("{one_process} (LAMMPS reports this when the box is created)")));
    }
    let mut i = 4;
    while i < a.len() {
        match a.word(i) {
            "grid" => {
                a.require(i + 2)?;
                match a.word(i + 1) {
                    "onelevel" | "numa" => i += 2,
                    "twolevel" => {
                        a.require(i + 6)?;
                        if a.int(i + 2)? != 1 {
                            return Err(DeckError::illegal("Processors twogrid requires proc count be a multiple of core count").at_word(i + 2));
                        }
                        i += 6;
                    }
                    "custom" => return Err(DeckError::unsupported("processors grid custom").at_word(i + 1)),
                    _ => return Err(a.illegal(i + 1)),
                }
            }
            "map" => {
                a.require(i + 2)?;
                if !["cart", "cart/reorder", "xyz", "xzy", "yxz", "yzx", "zxy", "zyx"].contains(&a.word(i + 1)) {
                    return Err(a.illegal(i + 1));
                }
                i += 2;
            }
            "part" => return Err(DeckError::illegal("Cannot use processors part command without using partitions").at_word(i)),
            "file" => return Err(DeckError::unsupported("processors keyword file").at_word(i)),
            _ => return Err(a.illegal(i)),
        }
    }
    Ok(())
}

pub fn read_data(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    if it.sys.is_some() {
        return Err(DeckError::unsupported("read_data when a box already exists (add)").at_word(0));
    }
    if a.len() > 2 {
        return Err(DeckError::unsupported(format!("read_data keyword {}", a.word(2))).at_word(2));
    }
    if it.atom_style.is_none() {
        it.advise_at(0, "no atom_style before read_data: LAMMPS would use atom_style atomic and fail on this granular deck; assuming sphere");
    }
    let path = std::path::PathBuf::from(a.word(1));
    let d = data_file::read(&path).map_err(|e| {
        let mut err = DeckError::illegal(e.to_string()).at_word(1);
        if e.line == 0 {
            err = DeckError::illegal(e.message.clone()).at_word(1).with_help("the data file path is relative to the directory sablier runs in");
        }
        err
    })?;
    let lo = Vec3::new(d.lo[0], d.lo[1], d.lo[2]);
    let hi = Vec3::new(d.hi[0], d.hi[1], d.hi[2]);
    let mut domain = Domain::new(it.boundary, lo, hi);
    // The `xy xz yz` line makes the box triclinic (`ReadData::header`).
    if let Some([xy, xz, yz]) = d.tilt {
        if domain.shrink_wraps() {
            return Err(DeckError::unsupported("a triclinic box with shrink-wrapped boundaries").at_word(1));
        }
        (domain.triclinic, domain.xy, domain.xz, domain.yz) = (true, xy, xz, yz);
    }
    let tilted = domain.triclinic;
    two_d_box(it, &mut domain, 0)?;
    let mut atoms = Atoms::default();
    // Per axis: some atom's image flag was reset (LAMMPS warns once per axis, `Atom::data_atoms`).
    let mut reset_image = [false; 3];
    for row in &d.atoms {
        let mut x = Vec3::new(row.x[0], row.x[1], row.x[2]);
        let mut image = row.image;
        if it.dimension == 2 && image[2] != 0 {
            return Err(DeckError::illegal("Z-direction image flag must be 0 for 2d-systems").at_word(1).with_help(format!("atom {} (data file line {}) has z image {}", row.id, row.line, image[2])));
        }
        for k in 0..3 {
            if !domain.periodic(k) {
                if image[k] != 0 {
                    reset_image[k] = true;
                    image[k] = 0;
                }
                if it.boundary[k][0] == Side::Fixed && x[k] < lo[k] || it.boundary[k][1] == Side::Fixed && x[k] >= hi[k] {
                    return Err(DeckError::illegal("Did not assign all atoms correctly")
                        .at_word(1)
                        .with_help(format!("atom {} (data file line {}) lies outside the box along a fixed (f) axis", row.id, row.line)));
                }
            } else if !tilted {
                let p = hi[k] - lo[k];
                // LAMMPS wraps one period at a time (`Domain::remap`); so do we, but an atom millions of
                // periods away would take forever (or never move, once x + p == x), and overflow its image.
                if ((x[k] - lo[k]) / p).abs() > 1.0e6 {
                    return Err(DeckError::illegal("Atom coordinate is too far outside the periodic box")
                        .at_word(1)
                        .with_help(format!("atom {} (data file line {}) lies more than a million box lengths away along a periodic axis", row.id, row.line)));
                }
                while x[k] < lo[k] {
                    x[k] += p;
                    image[k] -= 1;
                }
                while x[k] >= hi[k] {
                    x[k] -= p;
                    image[k] += 1;
                }
            }
        }
        if tilted {
            // `Domain::remap` of a tilted box: in fractional coordinates, along its edges.
            domain.remap(&mut x, &mut image);
        }
        let radius = 0.5 * row.diameter;
        atoms.push(row.id, row.kind, x, radius, Atoms::sphere_mass(row.diameter, row.density), image);
    }
    if !d.velocities.is_empty() {
        let idx = atoms.index_of_tag();
        for v in &d.velocities {
            let Some(&i) = idx.get(&v.id) else {
                return Err(DeckError::illegal(format!("Invalid atom ID {} in Velocities section of data file (line {})", v.id, v.line)).at_word(1));
            };
            atoms.v[i] = Vec3::new(v.v[0], v.v[1], v.v[2]);
            atoms.omega[i] = Vec3::new(v.omega[0], v.omega[1], v.omega[2]);
        }
    }
    domain.reset_box(&atoms);
    let g = |v: f64| cfmt::format_f64("%#.8g", v).unwrap_or_else(|_| v.to_string());
    let mut msg = String::from("Reading data file ...\n");
    let corners = format!("({} {} {}) to ({} {} {})", g(lo[0]), g(lo[1]), g(lo[2]), g(hi[0]), g(hi[1]), g(hi[2]));
    if tilted {
        msg += &format!("  triclinic box = {corners} with tilt ({} {} {})\n", g(domain.xy), g(domain.xz), g(domain.yz));
    } else {
        msg += &format!("  orthogonal box = {corners}\n");
    }
    msg += "  1 by 1 by 1 MPI processor grid\n  reading atoms ...\n";
    msg += &format!("  {} atoms\n", atoms.len());
    if !d.velocities.is_empty() {
        msg += &format!("  reading velocities ...\n  {} velocities\n", d.velocities.len());
    }
    it.console.message(&msg);
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        if reset_image[k] {
            it.warn(format!("Non-zero imageflag(s) in {} direction for non-periodic boundary reset to zero", axis));
        }
    }
    if let (Some(hint), Some(style)) = (&d.style_hint, &it.atom_style) {
        // LAMMPS never says so for a sphere file: it reads the style from the header, cut at '#', before the
        // Atoms line (`ReadData::header`), so the style it compares is empty. Said here as sablier's own note.
        if hint != style {
            it.advise(format!("the data file's Atoms section is marked '{}' but is read as atom_style {}", hint, style));
        }
    }
    let mut sys = System::new(it.units, atoms, domain, d.ntypes.max(1));
    sys.sort = it.sort.clone();
    sys.natoms_read = d.atoms.len();
    it.plan.data_file = Some(a.word(1).to_string());
    it.sys = Some(sys);
    apply_pending(it);
    Ok(())
}

/// The bit of group `name`, defining it if it is new (LAMMPS's `Group::find_or_create`, 32 groups at most).
fn group_bit_or_new(sys: &mut crate::engine::system::System, name: &str) -> Result<u32, DeckError> {
    if let Some(b) = sys.group_bit(name) {
        return Ok(b);
    }
    if sys.groups.len() >= 32 {
        return Err(DeckError::illegal("Too many groups").at_word(1));
    }
    sys.groups.push(name.to_string());
    Ok(1u32 << (sys.groups.len() - 1))
}

pub fn group(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    if it.sys.is_none() {
        return Err(DeckError::illegal("Group command before simulation box is defined").at_word(0).with_help("move the `group` lines after `read_data`"));
    }
    let name = a.word(1).to_string();
    let style = a.word(2);
    if style == "delete" {
        return Err(DeckError::unsupported("group delete").at_word(2));
    }
    if style == "dynamic" || style == "static" {
        return group_dynamic(it, a);
    }
    if style == "region" && a.has(3) {
        it.pose_region(a.word(3)).map_err(|e| e.at_word(3))?;
    }
    let regions = it.regions.clone();
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    let bit = group_bit_or_new(sys, &name)?;
    let n = sys.atoms.len();
    let mut sel = vec![false; n];
    match style {
        "type" | "id" if matches!(a.word(3), "<" | "<=" | ">" | ">=" | "==" | "!=" | "<>") => {
            // `group G id|type OP N` (and `<> N1 N2`, both bounds included), as LAMMPS's Group::assign.
            let op = a.word(3);
            let want = if op == "<>" { 6 } else { 5 };
            if a.len() != want {
                return Err(a.illegal(a.len().min(want - 1)));
            }
            let (b1, b2) = (a.int(4)?, if op == "<>" { a.int(5)? } else { 0 });
            for (k, s) in sel.iter_mut().enumerate() {
                let v = if style == "type" { sys.atoms.kind[k] as i64 } else { sys.atoms.tag[k] };
                *s = match op {
                    "<" => v < b1,
                    "<=" => v <= b1,
                    ">" => v > b1,
                    ">=" => v >= b1,
                    "==" => v == b1,
                    "!=" => v != b1,
                    _ => v >= b1 && v <= b2,
                };
            }
        }
        "type" | "id" => {
            a.require(4)?;
            let mut ranges = Vec::new();
            for i in 3..a.len() {
                let w = a.word(i);
                let parts: Vec<&str> = w.split(':').collect();
                let p = |s: &str| s.parse::<i64>().map_err(|_| DeckError::illegal(format!("Expected integer parameter instead of '{}' in input script or data file", w)).at_word(i));
                let r = match parts.len() {
                    1 => (p(parts[0])?, p(parts[0])?, 1),
                    2 => (p(parts[0])?, p(parts[1])?, 1),
                    3 => (p(parts[0])?, p(parts[1])?, p(parts[2])?),
                    _ => return Err(a.illegal(i)),
                };
                if r.2 <= 0 {
                    return Err(a.illegal(i));
                }
                ranges.push(r);
            }
            for (k, s) in sel.iter_mut().enumerate() {
                let v = if style == "type" { sys.atoms.kind[k] as i64 } else { sys.atoms.tag[k] };
                *s = ranges.iter().any(|&(lo, hi, st)| v >= lo && v <= hi && (v - lo) % st == 0);
            }
        }
        "region" => {
            if a.len() != 4 {
                return Err(a.illegal(3));
            }
            let r = regions.iter().find(|r| r.id == a.word(3)).ok_or_else(|| DeckError::illegal("Group region ID does not exist").at_word(3))?;
            for (k, s) in sel.iter_mut().enumerate() {
                *s = r.matches(&sys.atoms.x[k]);
            }
        }
        "subtract" | "union" | "intersect" => {
            a.require(4)?;
            let mut bits = Vec::new();
            for i in 3..a.len() {
                bits.push(sys.group_bit(a.word(i)).ok_or_else(|| DeckError::illegal("Group ID does not exist").at_word(i))?);
                if sys.fixes.iter().any(|f| f.id == format!("GROUP_{}", a.word(i))) {
                    let verb = match style {
                        "subtract" => "subtract",
                        "union" => "union",
                        _ => "intersect",
                    };
                    return Err(DeckError::illegal(format!("Cannot {} groups using a dynamic group", verb)).at_word(i));
                }
            }
            for (k, s) in sel.iter_mut().enumerate() {
                let m = sys.atoms.mask[k];
                *s = match style {
                    "subtract" => m & bits[0] != 0 && bits[1..].iter().all(|b| m & b == 0),
                    "union" => bits.iter().any(|b| m & b != 0),
                    _ => bits.iter().all(|b| m & b != 0),
                };
            }
        }
        "empty" if a.len() != 3 => return Err(a.illegal(3)),
        "empty" => {}
        other => return Err(DeckError::unsupported(format!("group style {}", other)).at_word(2).with_help(format!("sablier supports group {}", GROUP_STYLES.join(", ")))),
    }
    let mut count = 0;
    for (k, s) in sel.iter().enumerate() {
        if *s {
            sys.atoms.mask[k] |= bit;
        }
        if sys.atoms.mask[k] & bit != 0 {
            count += 1;
        }
    }
    it.console.message(&format!("{} atoms in group {}\n", count, name));
    Ok(())
}

/// Group styles sablier implements (`sablier list` prints them).
pub const GROUP_STYLES: &[&str] = &["dynamic", "empty", "id", "intersect", "region", "static", "subtract", "type", "union"];

/// `group ID dynamic PARENT [region R] [var V] [every N]` and `group ID static` (`Group::assign`): the dynamic
/// group is LAMMPS's fix `GROUP_ID` on the parent group, added at the end of the fixes (replacing an earlier one of
/// the same group); `static` removes it and keeps the members it last set.
fn group_dynamic(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    use crate::engine::fixes::{Fix, FixKind, GroupDynamic};
    let name = a.word(1).to_string();
    let fix_id = format!("GROUP_{}", name);
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    if a.word(2) == "static" {
        if a.len() != 3 {
            return Err(a.illegal(a.len() - 1));
        }
        if sys.group_bit(&name).is_none() {
            sys.groups.push(name.clone());
        }
        sys.fixes.retain(|f| f.id != fix_id);
        let bit = sys.group_bit(&name).unwrap_or(0);
        let count = sys.atoms.mask.iter().filter(|&&m| m & bit != 0).count();
        it.console.message(&format!("{} atoms in group {}\n", count, name));
        return Ok(());
    }
    // LAMMPS wants at least one keyword after the parent (`narg < 4` in Group::assign).
    if a.len() < 5 {
        return Err(DeckError::illegal("Illegal group command").at_word(a.len() - 1).with_help("give the parent group and at least one of region, var, every"));
    }
    if a.word(3) == name {
        return Err(DeckError::illegal("Group dynamic cannot reference itself").at_word(3));
    }
    let Some(parent) = sys.group_bit(a.word(3)) else {
        return Err(DeckError::illegal("Group dynamic parent group does not exist").at_word(3));
    };
    if name == "all" {
        return Err(DeckError::illegal("Group all cannot be made dynamic").at_word(1));
    }
    let (mut region, mut var, mut every) = (None, None, 1i64);
    let mut i = 4;
    while i < a.len() {
        if !a.has(i + 1) {
            return Err(DeckError::illegal("Illegal group command").at_word(i));
        }
        match a.word(i) {
            "region" => {
                if !it.regions.iter().any(|r| r.id == a.word(i + 1)) {
                    return Err(DeckError::illegal("Region ID for group dynamic does not exist").at_word(i + 1));
                }
                region = Some(a.word(i + 1).to_string());
            }
            "var" => {
                if !it.vars.contains(a.word(i + 1)) {
                    return Err(DeckError::illegal("Variable name for group dynamic does not exist").at_word(i + 1));
                }
                var = Some(a.word(i + 1).to_string());
            }
            "every" => {
                every = a.int(i + 1)?;
                if every <= 0 {
                    return Err(DeckError::illegal("Illegal group command").at_word(i + 1));
                }
            }
            "property" => return Err(DeckError::unsupported("group dynamic property (custom per-atom vectors)").at_word(i)),
            _ => return Err(DeckError::illegal("Illegal group command").at_word(i)),
        }
        i += 2;
    }
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    let gbit = group_bit_or_new(sys, &name)?;
    sys.fixes.retain(|f| f.id != fix_id);
    let kind = FixKind::GroupDynamic(GroupDynamic { gbit, region, var, every });
    sys.fixes.push(Fix { id: fix_id, group: a.word(3).to_string(), groupbit: parent, kind });
    it.console.message(&format!("dynamic group {} defined\n", name));
    Ok(())
}

/// Region styles sablier implements: `region` accepts these and no others (`sablier list` prints them).
pub const REGION_STYLES: &[&str] = &["block", "cone", "cylinder", "intersect", "plane", "prism", "sphere", "union"];

pub fn region(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    // `region ID delete` (`Domain::delete_region`): a fix that uses it finds the region again by ID at the next run.
    if a.word(2) == "delete" {
        if a.len() != 3 {
            return Err(a.illegal(a.len() - 1));
        }
        let Some(k) = it.regions.iter().position(|r| r.id == a.word(1)) else {
            return Err(DeckError::illegal("Delete region ID does not exist").at_word(1));
        };
        it.regions.remove(k);
        return Ok(());
    }
    a.require(3)?;
    if !REGION_STYLES.contains(&a.word(2)) {
        return Err(DeckError::unsupported(format!("region style {}", a.word(2)))
            .at_word(2)
            .with_help(format!("sablier supports region {}", REGION_STYLES.join(", "))));
    }
    let id = a.word(1).to_string();
    if it.regions.iter().any(|r| r.id == id) {
        return Err(DeckError::illegal("Reuse of region ID").at_word(1));
    }
    let (lo_box, hi_box) = match &it.sys {
        Some(s) => (s.domain.lo, s.domain.hi),
        None => (Vec3::repeat(f64::NAN), Vec3::repeat(f64::NAN)),
    };
    // `units lattice` is the default: numbers are in lattice spacings (1 before any `lattice` command).
    let box_units = (1..a.len().saturating_sub(1)).any(|i| a.word(i) == "units" && a.word(i + 1) == "box");
    let sc = if box_units { [1.0; 3] } else { it.lattice.spacing };
    let bound = |i: usize, k: usize, hi: bool| -> Result<f64, DeckError> {
        match a.word(i) {
            "INF" | "EDGE" if it.sys.is_none() && a.word(i) == "EDGE" => Err(DeckError::illegal("Cannot use region INF or EDGE when box does not exist").at_word(i)),
            "INF" => Ok(if hi { 1.0e20 } else { -1.0e20 }),
            "EDGE" => Ok(if hi { hi_box[k] } else { lo_box[k] }),
            _ => Ok(sc[k] * a.num(i)?),
        }
    };
    let (shape, mut i) = match a.word(2) {
        "block" => {
            a.require(9)?;
            let lo = Vec3::new(bound(3, 0, false)?, bound(5, 1, false)?, bound(7, 2, false)?);
            let hi = Vec3::new(bound(4, 0, true)?, bound(6, 1, true)?, bound(8, 2, true)?);
            for k in 0..3 {
                if lo[k] > hi[k] {
                    return Err(DeckError::illegal("Illegal region block command").at_word(3 + 2 * k));
                }
            }
            (Shape::Block { lo, hi }, 9)
        }
        "prism" => {
            a.require(12)?;
            // `RegPrism` asks for a box before INF as well as EDGE (a block only before EDGE).
            if it.sys.is_none() {
                if let Some(w) = (3..9).find(|&w| a.word(w) == "INF") {
                    return Err(DeckError::illegal("Cannot use region INF or EDGE when box does not exist").at_word(w));
                }
            }
            let lo = Vec3::new(bound(3, 0, false)?, bound(5, 1, false)?, bound(7, 2, false)?);
            let hi = Vec3::new(bound(4, 0, true)?, bound(6, 1, true)?, bound(8, 2, true)?);
            // xy and xz scale with the x spacing, yz with the y spacing.
            let (xy, xz, yz) = (sc[0] * a.num(9)?, sc[0] * a.num(10)?, sc[1] * a.num(11)?);
            // Zero thickness would make the inverse blow up; a tilt needs both axes it couples bounded on one end.
            let unbounded = |k: usize| lo[k] == -1.0e20 && hi[k] == 1.0e20;
            let bad_tilt = (xy != 0.0 && (unbounded(0) || unbounded(1))) || (xz != 0.0 && (unbounded(0) || unbounded(2))) || (yz != 0.0 && (unbounded(1) || unbounded(2)));
            if (0..3).any(|k| lo[k] >= hi[k]) || bad_tilt {
                return Err(DeckError::illegal("Illegal region prism command").at_word(2));
            }
            (Shape::Prism(crate::engine::region::Prism::new(lo, hi, xy, xz, yz)), 12)
        }
        "cylinder" => {
            a.require(9)?;
            let axis = match a.word(3) {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => return Err(a.illegal(3)),
            };
            if a.word(4).starts_with("v_") || a.word(5).starts_with("v_") || a.word(6).starts_with("v_") {
                return Err(DeckError::unsupported("region cylinder with variable centre or radius").at_word(4));
            }
            let (p, q) = match axis {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            let c1 = sc[p] * a.num(4)?;
            let c2 = sc[q] * a.num(5)?;
            let radius = sc[p] * a.num(6)?;
            if radius <= 0.0 {
                return Err(DeckError::illegal("Illegal region cylinder command").at_word(6));
            }
            let lo = bound(7, axis, false)?;
            let hi = bound(8, axis, true)?;
            (Shape::Cylinder { axis, c1, c2, radius, lo, hi }, 9)
        }
        "cone" => {
            a.require(10)?;
            let axis = match a.word(3) {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => return Err(DeckError::illegal("Illegal region cylinder command").at_word(3)),
            };
            if (4..10).any(|k| a.word(k).starts_with("v_")) {
                return Err(DeckError::unsupported("region cone with variable dimensions").at_word(4));
            }
            let (p, q) = match axis {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            // The radii are scaled by the first of the other axes' spacings, as in LAMMPS.
            let (c1, c2) = (sc[p] * a.num(4)?, sc[q] * a.num(5)?);
            let (rlo, rhi) = (sc[p] * a.num(6)?, sc[p] * a.num(7)?);
            let lo = bound(8, axis, false)?;
            // LAMMPS 29Sep2021 tests the lo word for EDGE where it means the hi one, and for a y cone takes the box's
            // hi after INF (`region_cone.cpp`): reproduced.
            let hi = match a.word(9) {
                "INF" if axis == 1 => hi_box[1],
                "INF" => 1.0e20,
                _ if a.word(8) == "EDGE" => hi_box[axis],
                _ => bound(9, axis, true)?,
            };
            if rlo < 0.0 || rhi < 0.0 || (rlo == 0.0 && rhi == 0.0) {
                return Err(DeckError::illegal("Illegal radius in region cone command").at_word(6));
            }
            if hi == lo {
                return Err(DeckError::illegal("Illegal cone length in region cone command").at_word(8));
            }
            (Shape::Cone(crate::engine::region::Cone { axis, c1, c2, rlo, rhi, lo, hi }), 10)
        }
        "sphere" => {
            a.require(7)?;
            if (3..7).any(|k| a.word(k).starts_with("v_")) {
                return Err(DeckError::unsupported("region sphere with variable centre or radius").at_word(3));
            }
            let centre = Vec3::new(sc[0] * a.num(3)?, sc[1] * a.num(4)?, sc[2] * a.num(5)?);
            // LAMMPS scales the radius by the x lattice spacing, as for a cylinder.
            let radius = sc[0] * a.num(6)?;
            if radius < 0.0 {
                return Err(DeckError::illegal("Illegal region sphere command").at_word(6));
            }
            (Shape::Sphere { centre, radius }, 7)
        }
        "plane" => {
            a.require(9)?;
            let point = Vec3::new(sc[0] * a.num(3)?, sc[1] * a.num(4)?, sc[2] * a.num(5)?);
            // The normal is scaled like a point before it is made a unit vector, as in LAMMPS.
            let n = Vec3::new(sc[0] * a.num(6)?, sc[1] * a.num(7)?, sc[2] * a.num(8)?);
            let rsq = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
            if rsq == 0.0 {
                return Err(DeckError::illegal("Illegal region plane command").at_word(6).with_help("the normal must not be zero"));
            }
            let normal = Vec3::new(n[0] / rsq.sqrt(), n[1] / rsq.sqrt(), n[2] / rsq.sqrt());
            (Shape::Plane { point, normal }, 9)
        }
        style @ ("union" | "intersect") => {
            if a.len() < 5 {
                return Err(a.illegal(a.len() - 1));
            }
            let n = a.int(3)?;
            if n < 2 || 4 + n as usize > a.len() {
                return Err(DeckError::illegal("Illegal region command").at_word(3));
            }
            let mut subs = Vec::new();
            for k in 4..4 + n as usize {
                let Some(r) = it.regions.iter().find(|r| r.id == a.word(k)) else {
                    let help = crate::interpreter::error::did_you_mean(a.word(k), it.regions.iter().map(|r| r.id.as_str())).unwrap_or_else(|| "define it with `region` first".into());
                    return Err(DeckError::illegal(format!("Region {} region ID does not exist", style)).at_word(k).with_help(help));
                };
                subs.push(r.clone());
            }
            let shape = if style == "union" { Shape::Union(subs) } else { Shape::Intersect(subs) };
            (shape, 4 + n as usize)
        }
        other => return Err(DeckError::unsupported(format!("region style {}", other)).at_word(2).with_help("sablier supports region block, cylinder, sphere, plane, prism, union and intersect")),
    };
    let combined = matches!(shape, Shape::Union(_) | Shape::Intersect(_));
    let mut r = Region::new(id, shape, crate::engine::region::next_serial());
    let mut motion = crate::engine::region::Motion { displacement: [None, None, None], moves: false, rotation: None };
    while i < a.len() {
        match a.word(i) {
            "units" => {
                match a.word(i + 1) {
                    "box" => {}
                    "lattice" => {}
                    _ => return Err(a.illegal(i + 1)),
                }
                i += 2;
            }
            "side" => {
                r.interior = match a.word(i + 1) {
                    "in" => true,
                    "out" => false,
                    _ => return Err(a.illegal(i + 1)),
                };
                i += 2;
            }
            "open" if !matches!(r.shape, Shape::Block { .. } | Shape::Prism(_) | Shape::Cylinder { .. } | Shape::Cone(_)) => return Err(DeckError::unsupported(format!("region {} with open faces", a.word(2))).at_word(i)),
            "open" => {
                let f = a.int(i + 1)?;
                if !(1..=6).contains(&f) {
                    return Err(a.illegal(i + 1));
                }
                if f > 3 && matches!(r.shape, Shape::Cylinder { .. }) {
                    return Err(DeckError::illegal("Invalid region cylinder open setting").at_word(i + 1));
                }
                if f > 3 && matches!(r.shape, Shape::Cone(_)) {
                    return Err(DeckError::illegal("Invalid region cone open setting").at_word(i + 1));
                }
                r.open[(f - 1) as usize] = true;
                i += 2;
            }
            "move" => {
                if !a.has(i + 3) {
                    return Err(a.illegal(a.len() - 1));
                }
                for k in 0..3 {
                    let w = a.word(i + 1 + k);
                    if w != "NULL" {
                        let Some(name) = w.strip_prefix("v_") else { return Err(a.illegal(i + 1 + k).with_help("move takes v_name or NULL for each axis")) };
                        motion.displacement[k] = Some(name.to_string());
                    }
                }
                motion.moves = true;
                i += 4;
            }
            "rotate" => {
                if !a.has(i + 7) {
                    return Err(a.illegal(a.len() - 1));
                }
                let Some(name) = a.word(i + 1).strip_prefix("v_") else { return Err(a.illegal(i + 1).with_help("rotate takes the angle as v_name")) };
                let point = Vec3::new(a.num(i + 2)?, a.num(i + 3)?, a.num(i + 4)?);
                let axis = Vec3::new(a.num(i + 5)?, a.num(i + 6)?, a.num(i + 7)?);
                let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
                if len == 0.0 {
                    return Err(DeckError::illegal("Region cannot have 0 length rotation vector").at_word(i + 5));
                }
                let runit = Vec3::new(axis[0] / len, axis[1] / len, axis[2] / len);
                motion.rotation = Some(crate::engine::region::Rotation { var: name.to_string(), point, axis, runit });
                i += 8;
            }
            _ => return Err(a.illegal(i)),
        }
    }
    if motion.moves || motion.rotation.is_some() {
        if combined {
            return Err(DeckError::illegal("Region union or intersect cannot be dynamic").at_word(2));
        }
        // `Region::init` at the definition: the motion's variables must exist and be equal-style.
        let mut names: Vec<(usize, &String)> = motion.displacement.iter().enumerate().filter_map(|(k, n)| n.as_ref().map(|n| (k, n))).collect();
        if let Some(r) = &motion.rotation {
            names.push((3, &r.var));
        }
        for (k, name) in names {
            let at = (1..a.len()).find(|&w| a.word(w) == format!("v_{}", name)).unwrap_or(2);
            if !it.vars.contains(name) {
                return Err(DeckError::illegal("Variable name for region does not exist").at_word(at));
            }
            if !matches!(it.vars.get(name), Some(crate::interpreter::variables::VarStyle::Equal { .. })) {
                let text = if k == 0 { "Variable for region is invalid style" } else { "Variable for region is not equal style" };
                return Err(DeckError::illegal(text).at_word(at));
            }
        }
        // The rotation point is in lattice units unless `units box` (the axis is a direction, not scaled).
        if let Some(rot) = motion.rotation.as_mut() {
            rot.point = Vec3::new(rot.point[0] * sc[0], rot.point[1] * sc[1], rot.point[2] * sc[2]);
        }
        r.motion = Some(motion);
    }
    if r.volume() == Some(0.0) {
        it.advise_at(2, format!("region {} has zero volume: only points lying exactly on it are inside it (a lattice plane that falls on it, or nothing)", r.id));
    }
    it.regions.push(r);
    Ok(())
}

/// `neighbor` styles sablier builds lists with (`multi/old` is not one).
pub const NEIGHBOR_STYLES: &[&str] = &["bin", "multi", "nsq"];

pub fn neighbor(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 3 {
        return Err(a.illegal(a.len().min(3)));
    }
    let skin = a.num(1)?;
    if skin < 0.0 {
        return Err(a.illegal(1));
    }
    let mut n = it.pending_neigh();
    match a.word(2) {
        "bin" | "nsq" => n.multi = None,
        // LAMMPS keeps collections given by neigh_modify when `multi` is given again (`custom_collection_flag`).
        "multi" => n.multi = n.multi.take().or(Some(Collections::ByType(None))),
        "multi/old" => return Err(DeckError::unsupported("neighbor style multi/old").at_word(2).with_help("`neighbor ... multi` (LAMMPS's current multi) is supported")),
        _ => return Err(a.illegal(2)),
    }
    it.set_neigh(n);
    it.plan.neighbor_skin = Some(skin);
    if let Some(s) = &mut it.sys {
        s.neighbor.settings.skin = skin;
    }
    Ok(())
}

pub fn neigh_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(2)?;
    let mut i = 1;
    let mut settings = it.pending_neigh();
    while i < a.len() {
        match a.word(i) {
            "delay" => {
                settings.delay = nonneg(a, i + 1)?;
                i += 2
            }
            "every" => {
                settings.every = nonneg(a, i + 1)?.max(1);
                if a.int(i + 1)? <= 0 {
                    return Err(a.illegal(i + 1));
                }
                i += 2
            }
            "check" => {
                settings.check = a.yes_no(i + 1)?;
                i += 2
            }
            "once" => {
                a.yes_no(i + 1)?;
                return Err(DeckError::unsupported("neigh_modify once").at_word(i));
            }
            "binsize" => {
                // LAMMPS takes any number; zero or less means no binsize of the user's.
                settings.binsize = a.num(i + 1)?.max(0.0);
                i += 2
            }
            // Page sizes of LAMMPS's neighbor storage: sablier's rows grow as needed.
            "one" | "page" => {
                a.num(i + 1)?;
                i += 2
            }
            "cluster" => {
                a.yes_no(i + 1)?;
                i += 2
            }
            "collection/interval" | "collection/type" => {
                let kind = a.word(i);
                if settings.multi.is_none() {
                    return Err(DeckError::illegal(format!("Cannot use {kind} command without multi setting")).at_word(i));
                }
                let invalid = |k: usize| DeckError::illegal(format!("Invalid {kind} command")).at_word(k);
                if !a.has(i + 1) {
                    return Err(invalid(i));
                }
                let n = a.int(i + 1)?;
                if n < 1 {
                    // LAMMPS's wording for both keywords.
                    return Err(DeckError::illegal("Invalid collection/interval command").at_word(i + 1));
                }
                let n = n as usize;
                if !a.has(i + 1 + n) {
                    return Err(invalid(i));
                }
                settings.multi = Some(if kind == "collection/interval" {
                    let mut bounds: Vec<f64> = Vec::with_capacity(n);
                    for k in 0..n {
                        let b = a.num(i + 2 + k)?;
                        if bounds.last().is_some_and(|&p| p >= b) {
                            return Err(DeckError::illegal("Nonsequential interval cutoffs in collection/interval setting").at_word(i + 2 + k));
                        }
                        bounds.push(b);
                    }
                    Collections::Interval(bounds)
                } else {
                    let ntypes = it.sys.as_ref().map_or(0, |s| s.ntypes);
                    Collections::ByType(Some(collections_by_type(a, i + 2, n, ntypes)?))
                });
                i += 2 + n;
            }
            "exclude" => {
                if a.word(i + 1) == "type" {
                    let p = a.int(i + 2)?;
                    let q = a.int(i + 3)?;
                    if p < 1 || q < 1 {
                        return Err(a.illegal(i + 2));
                    }
                    settings.exclude.push((p as usize, q as usize));
                    i += 4;
                } else if a.word(i + 1) == "none" {
                    settings.exclude.clear();
                    i += 2;
                } else {
                    return Err(DeckError::unsupported(format!("neigh_modify exclude {}", a.word(i + 1))).at_word(i + 1));
                }
            }
            _ => return Err(a.illegal(i)),
        }
    }
    it.set_neigh(settings);
    Ok(())
}

/// `neigh_modify collection/type N list1 ... listN`: each list is types and ranges (`utils::bounds`) joined by
/// commas; every type must be in exactly one collection. Returns each type's collection (entry 0 unused).
fn collections_by_type(a: &Args, first: usize, n: usize, ntypes: usize) -> Result<Vec<usize>, DeckError> {
    let mut of_type: Vec<Option<usize>> = vec![None; ntypes + 1];
    for c in 0..n {
        let k = first + c;
        for part in a.word(k).split(',') {
            let bad = || DeckError::illegal(format!("Numeric index {part} is out of bounds (1-{ntypes})")).at_word(k);
            let parse = |s: &str| s.parse::<usize>().map_err(|_| DeckError::illegal(format!("Invalid range string: {part}")).at_word(k));
            let (lo, hi) = match part.split_once('*') {
                None => {
                    let t = parse(part)?;
                    (t, t)
                }
                Some((l, h)) => (if l.is_empty() { 1 } else { parse(l)? }, if h.is_empty() { ntypes } else { parse(h)? }),
            };
            if lo < 1 || hi > ntypes || lo > hi {
                return Err(bad());
            }
            for slot in &mut of_type[lo..=hi] {
                if slot.replace(c).is_some() {
                    // LAMMPS's spelling ("commnd"), kept so its users find it.
                    return Err(DeckError::illegal("Type specified more than once in collection/type commnd").at_word(k));
                }
            }
        }
    }
    if of_type.iter().skip(1).any(|t| t.is_none()) {
        return Err(DeckError::illegal("Type missing in collection/type commnd").at_word(first - 2));
    }
    Ok(of_type.into_iter().map(|t| t.unwrap_or(0)).collect())
}

fn nonneg(a: &Args, i: usize) -> Result<u64, DeckError> {
    let v = a.int(i)?;
    if v < 0 {
        return Err(a.illegal(i));
    }
    Ok(v as u64)
}

pub fn timestep(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    let dt = a.num(1)?;
    it.plan.timestep = Some(dt);
    match &mut it.sys {
        Some(s) => s.dt = dt,
        None => it.plan.pending_dt = Some(dt),
    }
    Ok(())
}

impl Interpreter {
    /// Neighbor settings in force (those of the system once it exists).
    pub fn pending_neigh(&self) -> crate::engine::neighbor::NeighborSettings {
        match &self.sys {
            Some(s) => s.neighbor.settings.clone(),
            None => self.plan.pending_neigh.clone().unwrap_or_else(|| crate::engine::neighbor::NeighborSettings { skin: self.units.default_skin, ..Default::default() }),
        }
    }
    pub fn set_neigh(&mut self, s: crate::engine::neighbor::NeighborSettings) {
        match &mut self.sys {
            Some(sys) => sys.neighbor.settings = s,
            None => self.plan.pending_neigh = Some(s),
        }
    }
}

/// Settings given before the box existed take effect when it is created.
pub fn apply_pending(it: &mut Interpreter) {
    let skin = it.plan.neighbor_skin;
    let dt = it.plan.pending_dt.take();
    let neigh = it.plan.pending_neigh.take();
    if let Some(s) = &mut it.sys {
        if let Some(mut n) = neigh {
            if let Some(sk) = skin {
                n.skin = sk;
            }
            s.neighbor.settings = n;
        } else if let Some(sk) = skin {
            s.neighbor.settings.skin = sk;
        }
        if let Some(d) = dt {
            s.dt = d;
        }
    }
}
