//! Changing atoms that exist: set, displace_atoms, velocity (`src/set.cpp`, `displace_atoms.cpp`,
//! `velocity.cpp`). Values come from constants or atom-style variables; the per-atom random streams
//! follow LAMMPS's recipes (`RanPark` reseeded from each atom's position, or one stream over atom IDs).

use crate::engine::random_park::RanPark;
use crate::engine::Vec3;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// A value that is either one number for all atoms or an atom-style variable.
enum Value {
    Const(f64),
    PerAtom(Vec<f64>),
}

impl Value {
    fn at(&self, i: usize) -> f64 {
        match self {
            Value::Const(v) => *v,
            Value::PerAtom(v) => v[i],
        }
    }
}

fn need_box(it: &Interpreter, what: &str) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal(format!("{} command before simulation box is defined", what)).at_word(0));
    }
    Ok(())
}

/// Reads word `i` as a number or `v_name` of an atom-style variable evaluated for the atoms of `bit`.
fn value(it: &mut Interpreter, a: &Args, i: usize, bit: u32, cmd: &str) -> Result<Value, DeckError> {
    let w = a.word(i);
    if let Some(name) = w.strip_prefix("v_") {
        if !it.vars.contains(name) {
            return Err(DeckError::illegal(format!("Variable name for {} command does not exist", cmd)).at_word(i));
        }
        if !it.is_atom_variable(name) {
            return Err(DeckError::illegal(format!("Variable for {} command is invalid style", cmd)).at_word(i).with_help("this needs an atom-style variable (`variable NAME atom ...`)"));
        }
        let v = it.eval_atom_variable(name, bit).map_err(|e| it.err_at(i, e))?;
        return Ok(Value::PerAtom(v));
    }
    Ok(Value::Const(a.num(i)?))
}

/// `set atom|type|group|region ID keyword value ...`.
pub fn set(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    need_box(it, "Set")?;
    a.require(4)?;
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    if sys.atoms.is_empty() {
        return Err(DeckError::illegal("Set command with no atoms existing").at_word(0));
    }
    let n = sys.atoms.len();
    let select: Vec<bool> = match a.word(1) {
        "type" => {
            let (lo, hi) = a.bounds(2, sys.ntypes)?;
            (0..n).map(|i| (lo..=hi).contains(&sys.atoms.kind[i])).collect()
        }
        "atom" => {
            let (lo, hi) = a.bounds(2, i32::MAX as usize)?;
            (0..n).map(|i| sys.atoms.tag[i] >= lo as i64 && sys.atoms.tag[i] <= hi as i64).collect()
        }
        "group" => {
            let bit = sys.group_bit(a.word(2)).ok_or_else(|| DeckError::illegal("Could not find set group ID").at_word(2))?;
            (0..n).map(|i| sys.atoms.mask[i] & bit != 0).collect()
        }
        "region" => {
            if !it.regions.iter().any(|r| r.id == a.word(2)) {
                return Err(DeckError::illegal("Set region ID does not exist").at_word(2));
            }
            // `Set::selection` calls `Region::prematch`: a moving region is where its variables put it now.
            it.pose_region(a.word(2)).map_err(|e| e.at_word(2))?;
            let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
            let r = it.regions.iter().find(|r| r.id == a.word(2)).ok_or_else(|| a.illegal(2))?;
            (0..n).map(|i| r.matches(&sys.atoms.x[i])).collect()
        }
        "mol" => return Err(DeckError::unsupported("set mol (atom_style sphere has no molecule IDs)").at_word(1)),
        _ => return Err(a.illegal(1)),
    };
    it.console.message("Setting atom values ...\n");
    let mut i = 3;
    while i < a.len() {
        let key = a.word(i);
        if !a.has(i + 1) {
            return Err(a.illegal(i));
        }
        let mut count = 0usize;
        match key {
            "type/fraction" => {
                a.require(i + 4)?;
                let ntypes = it.sys.as_ref().map(|s| s.ntypes).unwrap_or(0);
                let newtype = a.int(i + 1)?;
                let fraction = a.num(i + 2)?;
                let seed = a.int(i + 3)?;
                if newtype < 1 || newtype as usize > ntypes || !(0.0..=1.0).contains(&fraction) {
                    return Err(DeckError::illegal("Invalid value in set command").at_word(if newtype < 1 || newtype as usize > ntypes { i + 1 } else { i + 2 }));
                }
                if seed <= 0 || seed > i32::MAX as i64 {
                    return Err(DeckError::illegal("Invalid random number seed in set command").at_word(i + 3));
                }
                let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
                let mut rng = RanPark::new(1);
                for k in 0..n {
                    if select[k] {
                        let x = sys.atoms.x[k];
                        rng.reset_at(seed as i32, &[x[0], x[1], x[2]]);
                        if rng.uniform() > fraction {
                            continue;
                        }
                        sys.atoms.kind[k] = newtype as usize;
                        count += 1;
                    }
                }
                i += 4;
            }
            "type" | "diameter" | "density" | "density/disc" | "mass" | "x" | "y" | "z" | "vx" | "vy" | "vz" => {
                let v = value(it, a, i + 1, 1, "set")?;
                if let Value::Const(c) = v {
                    if key.starts_with("density") && c <= 0.0 {
                        return Err(DeckError::illegal("Invalid density in set command").at_word(i + 1));
                    }
                }
                if key == "density/disc" && it.dimension != 2 {
                    return Err(DeckError::illegal("Density/disc option requires 2d simulation").at_word(i));
                }
                let ntypes = it.sys.as_ref().map(|s| s.ntypes).unwrap_or(0);
                let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
                let at = &mut sys.atoms;
                for k in (0..n).filter(|&k| select[k]) {
                    let d = v.at(k);
                    let tag = at.tag[k];
                    let bad = |msg: &str| DeckError::illegal(msg.to_string()).at_word(i + 1).with_help(format!("atom {} got the value {}", tag, d));
                    match key {
                        "type" => {
                            let t = d as i64;
                            if t < 1 || t as usize > ntypes {
                                return Err(bad("Invalid value in set command"));
                            }
                            at.kind[k] = t as usize;
                        }
                        "diameter" => {
                            if d < 0.0 {
                                return Err(bad("Invalid diameter in set command"));
                            }
                            at.radius[k] = 0.5 * d;
                        }
                        "density" => {
                            if d <= 0.0 {
                                return Err(bad("Invalid density in set command"));
                            }
                            let r = at.radius[k];
                            // Set::set: 4*PI/3 * r*r*r * density, or the density itself for a point particle.
                            at.rmass[k] = if r > 0.0 { 4.0 * std::f64::consts::PI / 3.0 * r * r * r * d } else { d };
                        }
                        // A disk's mass, PI r^2 density: the only way a 2-d deck gets one (create_atoms, read_data
                        // and fix pour give spheres' masses in 2-d too).
                        "density/disc" => {
                            if d <= 0.0 {
                                return Err(bad("Invalid density in set command"));
                            }
                            let r = at.radius[k];
                            at.rmass[k] = if r > 0.0 { std::f64::consts::PI * r * r * d } else { d };
                        }
                        "mass" => {
                            if d <= 0.0 {
                                return Err(bad("Invalid mass in set command"));
                            }
                            at.rmass[k] = d;
                        }
                        "x" => at.x[k][0] = d,
                        "y" => at.x[k][1] = d,
                        "z" => at.x[k][2] = d,
                        "vx" => at.v[k][0] = d,
                        "vy" => at.v[k][1] = d,
                        _ => at.v[k][2] = d,
                    }
                    count += 1;
                }
                i += 2;
            }
            // Set::set's `omega`: the three components, each a constant or an atom-style variable.
            "omega" => {
                if !a.has(i + 3) {
                    return Err(DeckError::illegal("Illegal set command").at_word(a.len() - 1));
                }
                let w = [value(it, a, i + 1, 1, "set")?, value(it, a, i + 2, 1, "set")?, value(it, a, i + 3, 1, "set")?];
                let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
                for k in (0..n).filter(|&k| select[k]) {
                    for (d, v) in w.iter().enumerate() {
                        sys.atoms.omega[k][d] = v.at(k);
                    }
                    count += 1;
                }
                i += 4;
            }
            _ => return Err(DeckError::unsupported(format!("set keyword {}", key)).at_word(i).with_help("sablier's set supports type, type/fraction, diameter, density, mass, x, y, z, vx, vy, vz, omega")),
        }
        it.console.message(&format!("  {} settings made for {}\n", count, key));
    }
    it.atoms_changed = true;
    Ok(())
}

fn group_bit(it: &Interpreter, a: &Args, i: usize, msg: &str) -> Result<u32, DeckError> {
    let sys = it.sys.as_ref().ok_or_else(|| a.illegal(0))?;
    sys.group_bit(a.word(i)).ok_or_else(|| {
        let help = crate::interpreter::error::did_you_mean(a.word(i), sys.groups.iter().map(|s| s.as_str())).unwrap_or_else(|| format!("defined groups: {}", sys.groups.join(", ")));
        DeckError::illegal(msg).at_word(i).with_help(help)
    })
}

/// Trailing `units box|lattice`: whether distances are in lattice spacings (the default).
fn lattice_units(a: &Args, from: usize) -> Result<bool, DeckError> {
    let mut lattice = true;
    let mut i = from;
    while i < a.len() {
        match a.word(i) {
            "units" => {
                lattice = match a.word(i + 1) {
                    "box" => false,
                    "lattice" => true,
                    _ => return Err(a.illegal(i + 1)),
                };
                i += 2;
            }
            _ => return Err(a.illegal(i)),
        }
    }
    Ok(lattice)
}

/// `displace_atoms group move dx dy dz | random dx dy dz seed [units box|lattice]`.
pub fn displace_atoms(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    need_box(it, "Displace_atoms")?;
    a.require(3)?;
    let bit = group_bit(it, a, 1, "Could not find displace_atoms group ID")?;
    it.console.message("Displacing atoms ...\n");
    match a.word(2) {
        "move" => {
            a.require(6)?;
            let lat = lattice_units(a, 6)?;
            for d in 0..3 {
                let scale = if lat { it.lattice.spacing[d] } else { 1.0 };
                let w = a.word(3 + d);
                let delta: Value = if let Some(name) = w.strip_prefix("v_") {
                    if it.is_atom_variable(name) {
                        value(it, a, 3 + d, bit, "displace_atoms")?
                    } else if it.vars.contains(name) {
                        Value::Const(it.eval_variable(name).map_err(|e| it.err_at(3 + d, e))?)
                    } else {
                        return Err(DeckError::illegal("Variable name for displace_atoms does not exist").at_word(3 + d));
                    }
                } else {
                    Value::Const(a.num(3 + d)?)
                };
                let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
                for k in 0..sys.atoms.len() {
                    if sys.atoms.mask[k] & bit != 0 {
                        sys.atoms.x[k][d] += scale * delta.at(k);
                    }
                }
            }
        }
        "random" => {
            a.require(7)?;
            let lat = lattice_units(a, 7)?;
            let s = if lat { it.lattice.spacing } else { [1.0; 3] };
            let dx = s[0] * a.num(3)?;
            let dy = s[1] * a.num(4)?;
            let dz = s[2] * a.num(5)?;
            let seed = a.int(6)?;
            if seed <= 0 || seed > i32::MAX as i64 {
                return Err(DeckError::illegal("Illegal displace_atoms random command").at_word(6).with_help("the seed must be a positive integer"));
            }
            let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
            let mut rng = RanPark::new(1);
            for k in 0..sys.atoms.len() {
                if sys.atoms.mask[k] & bit != 0 {
                    let x = sys.atoms.x[k];
                    rng.reset_at(seed as i32, &[x[0], x[1], x[2]]);
                    let p = &mut sys.atoms.x[k];
                    p[0] += dx * 2.0 * (rng.uniform() - 0.5);
                    p[1] += dy * 2.0 * (rng.uniform() - 0.5);
                    p[2] += dz * 2.0 * (rng.uniform() - 0.5);
                }
            }
        }
        "ramp" | "rotate" => return Err(DeckError::unsupported(format!("displace_atoms {}", a.word(2))).at_word(2)),
        _ => return Err(a.illegal(2)),
    }
    // Back into the periodic box (`Domain::remap`, any number of periods), then shrink-wrap.
    let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
    for k in 0..sys.atoms.len() {
        for d in 0..3 {
            if sys.domain.periodic(d) {
                let (lo, hi) = (sys.domain.lo[d], sys.domain.hi[d]);
                let p = hi - lo;
                // As read_data: one period at a time is LAMMPS's way and its bits, but a displacement of 1e20 box
                // lengths would loop for ages (forever once x + p == x; `lmp` hangs there).
                let x0 = sys.atoms.x[k][d];
                if !(((x0 - lo) / p).abs() <= 1.0e6) {
                    return Err(DeckError::illegal("Atom coordinate is too far outside the periodic box").at_word(3 + d).with_help(format!(
                        "atom {} would be at {} = {:e} box lengths from the box along a periodic axis (at most 10^6)",
                        sys.atoms.tag[k],
                        ["x", "y", "z"][d],
                        (x0 - lo) / p
                    )));
                }
                let x = &mut sys.atoms.x[k][d];
                while *x < lo {
                    *x += p;
                    sys.atoms.image[k][d] -= 1;
                }
                while *x >= hi {
                    *x -= p;
                    *x = x.max(lo);
                    sys.atoms.image[k][d] += 1;
                }
            }
        }
    }
    let atoms = sys.atoms.clone();
    sys.domain.reset_box(&atoms);
    let lost = (0..sys.atoms.len()).filter(|&k| sys.domain.outside(&sys.atoms.x[k])).count();
    if lost > 0 {
        let n = sys.atoms.len();
        // On one process LAMMPS keeps such atoms (its migration clamps them to the only processor) and says nothing
        // until the next run stops with "Lost atoms": this is sablier's own note.
        it.advise_at(2, format!("Lost atoms via displace_atoms: original {} current {} ({} moved out through a fixed boundary; the next run stops with Lost atoms)", n, n - lost, lost));
    }
    it.atoms_changed = true;
    Ok(())
}

/// `velocity group create T seed | set vx vy vz | zero linear | scale T` with dist, sum, mom, rot, loop, units.
pub fn velocity(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    need_box(it, "Velocity")?;
    a.require(3)?;
    let bit = group_bit(it, a, 1, "Could not find velocity group ID")?;
    let style = a.word(2);
    let nargs = match style {
        "create" => 2,
        "set" => 3,
        "scale" => 1,
        "zero" => 1,
        "ramp" => 6,
        _ => return Err(a.illegal(2)),
    };
    a.require(3 + nargs)?;
    let mut gaussian = false;
    let mut sum = false;
    let mut mom = true;
    let mut rot = false;
    let mut loop_style = "all";
    let mut lattice = true;
    let mut i = 3 + nargs;
    while i < a.len() {
        let w = a.word(i);
        if !a.has(i + 1) {
            return Err(a.illegal(i));
        }
        match w {
            "dist" => {
                gaussian = match a.word(i + 1) {
                    "uniform" => false,
                    "gaussian" => true,
                    _ => return Err(a.illegal(i + 1)),
                }
            }
            "sum" => sum = a.yes_no(i + 1)?,
            "mom" => mom = a.yes_no(i + 1)?,
            "rot" => rot = a.yes_no(i + 1)?,
            "loop" => {
                loop_style = match a.word(i + 1) {
                    "all" => "all",
                    "local" => "local",
                    "geom" => "geom",
                    _ => return Err(a.illegal(i + 1)),
                }
            }
            "units" => {
                lattice = match a.word(i + 1) {
                    "box" => false,
                    "lattice" => true,
                    _ => return Err(a.illegal(i + 1)),
                }
            }
            "temp" | "bias" | "rigid" => return Err(DeckError::unsupported(format!("velocity keyword {}", w)).at_word(i)),
            _ => return Err(a.illegal(i)),
        }
        i += 2;
    }
    match style {
        "set" => {
            let mut comps: [Option<Value>; 3] = [None, None, None];
            for d in 0..3 {
                let w = a.word(3 + d);
                comps[d] = if w == "NULL" {
                    None
                } else if let Some(name) = w.strip_prefix("v_") {
                    if it.is_atom_variable(name) {
                        Some(value(it, a, 3 + d, bit, "velocity set")?)
                    } else if it.vars.contains(name) {
                        Some(Value::Const(it.eval_variable(name).map_err(|e| it.err_at(3 + d, e))?))
                    } else {
                        return Err(DeckError::illegal("Variable name for velocity set does not exist").at_word(3 + d));
                    }
                } else {
                    // Only constants are scaled by the lattice spacing, as in Velocity::set.
                    let s = if lattice { it.lattice.spacing[d] } else { 1.0 };
                    Some(Value::Const(a.num(3 + d)? * s))
                };
            }
            // `Velocity::set`'s 2-d checks.
            if it.dimension == 2 {
                match &comps[2] {
                    Some(Value::Const(v)) if *v != 0.0 => return Err(DeckError::illegal("Cannot set non-zero z velocity for 2d simulation").at_word(5)),
                    Some(Value::Const(_)) | None => {}
                    Some(_) => return Err(DeckError::illegal("Cannot set variable z velocity for 2d simulation").at_word(5)),
                }
            }
            let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
            for k in 0..sys.atoms.len() {
                if sys.atoms.mask[k] & bit == 0 {
                    continue;
                }
                for (d, c) in comps.iter().enumerate() {
                    if let Some(c) = c {
                        if sum {
                            sys.atoms.v[k][d] += c.at(k);
                        } else {
                            sys.atoms.v[k][d] = c.at(k);
                        }
                    }
                }
            }
        }
        "ramp" => {
            // Velocity::ramp: component vdim goes linearly from vlo to vhi as coordinate dim goes from clo to chi
            // (clamped outside), every number scaled by the lattice spacing of its own axis with `units lattice`.
            let axis = |i: usize, names: [&str; 3]| names.iter().position(|n| *n == a.word(i)).ok_or_else(|| a.illegal(i));
            let vdim = axis(3, ["vx", "vy", "vz"])?;
            let cdim = axis(6, ["x", "y", "z"])?;
            let (vs, cs) = if lattice { (it.lattice.spacing[vdim], it.lattice.spacing[cdim]) } else { (1.0, 1.0) };
            let (v_lo, v_hi) = (vs * a.num(4)?, vs * a.num(5)?);
            let (c_lo, c_hi) = (cs * a.num(7)?, cs * a.num(8)?);
            let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
            for k in 0..sys.atoms.len() {
                if sys.atoms.mask[k] & bit == 0 {
                    continue;
                }
                // C's MAX and MIN macros (a > b ? a : b), not f64::max (which may pick either zero).
                let fraction = (sys.atoms.x[k][cdim] - c_lo) / (c_hi - c_lo);
                let fraction = if fraction > 0.0 { fraction } else { 0.0 };
                let fraction = if fraction < 1.0 { fraction } else { 1.0 };
                let vramp = v_lo + fraction * (v_hi - v_lo);
                if sum {
                    sys.atoms.v[k][vdim] += vramp;
                } else {
                    sys.atoms.v[k][vdim] = vramp;
                }
            }
        }
        "zero" => match a.word(3) {
            "linear" => zero_momentum(it, bit),
            "angular" => zero_rotation(it, bit).map_err(|e| e.at_word(3))?,
            _ => return Err(a.illegal(3)),
        },
        "scale" => {
            let t = a.num(3)?;
            let t_now = group_temperature(it, bit);
            rescale(it, bit, t_now, t);
        }
        _ => {
            let t = a.num(3)?;
            let seed = a.int(4)?;
            if seed <= 0 || seed > i32::MAX as i64 {
                return Err(DeckError::illegal("Illegal velocity create command").at_word(4).with_help("the seed must be a positive integer"));
            }
            let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
            let hold: Vec<Vec3> = sys.atoms.v.clone();
            let n = sys.atoms.len();
            let draw = |rng: &mut RanPark| -> [f64; 3] {
                if gaussian {
                    [rng.gaussian(), rng.gaussian(), rng.gaussian()]
                } else {
                    [rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5]
                }
            };
            let two_d = sys.domain.dimension == 2;
            let at = &mut sys.atoms;
            // In 2-D the z number is drawn and dropped: vz = 0.
            let mut assign = |k: usize, v: [f64; 3]| {
                let factor = 1.0 / at.rmass[k].sqrt();
                at.v[k] = Vec3::new(v[0] * factor, v[1] * factor, if two_d { 0.0 } else { v[2] * factor });
            };
            match loop_style {
                "all" => {
                    // One stream over atom IDs 1..N, so the result does not depend on storage order.
                    let mut by_tag = vec![usize::MAX; n + 1];
                    for k in 0..n {
                        let t = at.tag[k];
                        if t < 1 || t as usize > n || by_tag[t as usize] != usize::MAX {
                            return Err(DeckError::illegal("Atom IDs must be consecutive for velocity create loop all").at_word(2).with_help("use `loop geom` or `loop local`"));
                        }
                        by_tag[t as usize] = k;
                    }
                    let mut rng = RanPark::new(seed as i32);
                    for &k in by_tag.iter().skip(1) {
                        let v = draw(&mut rng);
                        if at.mask[k] & bit != 0 {
                            assign(k, v);
                        }
                    }
                }
                "local" => {
                    let mut rng = RanPark::new(seed as i32);
                    for _ in 0..100 {
                        rng.uniform();
                    }
                    for k in 0..n {
                        if at.mask[k] & bit != 0 {
                            let v = draw(&mut rng);
                            assign(k, v);
                        }
                    }
                }
                _ => {
                    let mut rng = RanPark::new(1);
                    for k in 0..n {
                        if at.mask[k] & bit != 0 {
                            let x = at.x[k];
                            rng.reset_at(seed as i32, &[x[0], x[1], x[2]]);
                            let v = draw(&mut rng);
                            assign(k, v);
                        }
                    }
                }
            }
            if mom {
                zero_momentum(it, bit);
            }
            if rot {
                zero_rotation(it, bit).map_err(|e| e.at_word(0))?;
            }
            let t_now = group_temperature(it, bit);
            rescale(it, bit, t_now, t);
            if sum {
                let sys = it.sys.as_mut().ok_or_else(|| a.illegal(0))?;
                for k in 0..n {
                    if sys.atoms.mask[k] & bit != 0 {
                        sys.atoms.v[k] += hold[k];
                    }
                }
            }
        }
    }
    Ok(())
}

/// `compute temp` of a group: Σ m v² / (dof kB) with dof = d N - d in d dimensions.
fn group_temperature(it: &Interpreter, bit: u32) -> f64 {
    let Some(sys) = it.sys.as_ref() else { return 0.0 };
    let a = &sys.atoms;
    let mut t = 0.0;
    let mut count = 0usize;
    for k in 0..a.len() {
        if a.mask[k] & bit != 0 {
            let v = &a.v[k];
            t += (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[k];
            count += 1;
        }
    }
    let d = sys.domain.dimension;
    let dof = (d * count) as f64 - d as f64;
    if dof > 0.0 {
        // LAMMPS multiplies by tfactor = mvv2e / (dof kB) (`ComputeTemp::dof_compute`); dividing by dof kB instead
        // differs in the last bit for some sums (velocity create then scales every atom by another factor).
        let tfactor = 1.0 / (dof * sys.units.boltz);
        t * tfactor
    } else {
        0.0
    }
}

fn rescale(it: &mut Interpreter, bit: u32, t_old: f64, t_new: f64) {
    let factor = if t_old > 0.0 { (t_new / t_old).sqrt() } else { 0.0 };
    if let Some(sys) = it.sys.as_mut() {
        for k in 0..sys.atoms.len() {
            if sys.atoms.mask[k] & bit != 0 {
                sys.atoms.v[k] *= factor;
            }
        }
    }
}

/// Removes the group's centre-of-mass velocity (`Velocity::zero_momentum`).
/// `Velocity::zero_rotation`: the group's angular velocity about its centre of mass (unwrapped coordinates:
/// `Group::xcm`, `angmom`, `inertia`, `omega`), taken off every atom's velocity as v -= w x r. The inverse of the
/// inertia tensor is LAMMPS's cofactor formula; a tensor of determinant <= 1e-6 (a flat or linear group, where
/// LAMMPS diagonalises it by Jacobi rotations) is refused.
fn zero_rotation(it: &mut Interpreter, bit: u32) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_mut() else { return Ok(()) };
    let (a, d) = (&mut sys.atoms, &sys.domain);
    let members: Vec<usize> = (0..a.len()).filter(|&k| a.mask[k] & bit != 0).collect();
    if members.is_empty() {
        return Err(DeckError::illegal("Cannot zero momentum of no atoms"));
    }
    let mut mass = 0.0;
    for &k in &members {
        mass += a.rmass[k];
    }
    let mut cm = [0.0; 3];
    for &k in &members {
        let u = d.unmap(&a.x[k], &a.image[k]);
        for c in 0..3 {
            cm[c] += u[c] * a.rmass[k];
        }
    }
    if mass > 0.0 {
        cm = cm.map(|c| c / mass);
    }
    let r: Vec<[f64; 3]> = (0..a.len())
        .map(|k| {
            let u = d.unmap(&a.x[k], &a.image[k]);
            [u[0] - cm[0], u[1] - cm[1], u[2] - cm[2]]
        })
        .collect();
    let rel = |k: usize| r[k];
    let (mut l, mut t) = ([0.0; 3], [[0.0f64; 3]; 3]);
    for &k in &members {
        let ([dx, dy, dz], m, v) = (rel(k), a.rmass[k], a.v[k]);
        l[0] += m * (dy * v[2] - dz * v[1]);
        l[1] += m * (dz * v[0] - dx * v[2]);
        l[2] += m * (dx * v[1] - dy * v[0]);
    }
    for &k in &members {
        let ([dx, dy, dz], m) = (rel(k), a.rmass[k]);
        t[0][0] += m * (dy * dy + dz * dz);
        t[1][1] += m * (dx * dx + dz * dz);
        t[2][2] += m * (dx * dx + dy * dy);
        t[0][1] -= m * dx * dy;
        t[1][2] -= m * dy * dz;
        t[0][2] -= m * dx * dz;
    }
    t[1][0] = t[0][1];
    t[2][1] = t[1][2];
    t[2][0] = t[0][2];
    let det = t[0][0] * t[1][1] * t[2][2] + t[0][1] * t[1][2] * t[2][0] + t[0][2] * t[1][0] * t[2][1] - t[0][0] * t[1][2] * t[2][1] - t[0][1] * t[1][0] * t[2][2] - t[2][0] * t[1][1] * t[0][2];
    if !(det > 1.0e-6) {
        return Err(DeckError::unsupported("zeroing the rotation of a group whose inertia tensor is singular (a flat or linear group)"));
    }
    let mut inv = [
        [t[1][1] * t[2][2] - t[1][2] * t[2][1], -(t[0][1] * t[2][2] - t[0][2] * t[2][1]), t[0][1] * t[1][2] - t[0][2] * t[1][1]],
        [-(t[1][0] * t[2][2] - t[1][2] * t[2][0]), t[0][0] * t[2][2] - t[0][2] * t[2][0], -(t[0][0] * t[1][2] - t[0][2] * t[1][0])],
        [t[1][0] * t[2][1] - t[1][1] * t[2][0], -(t[0][0] * t[2][1] - t[0][1] * t[2][0]), t[0][0] * t[1][1] - t[0][1] * t[1][0]],
    ];
    for row in inv.iter_mut() {
        for e in row.iter_mut() {
            *e /= det;
        }
    }
    let w: [f64; 3] = std::array::from_fn(|r| inv[r][0] * l[0] + inv[r][1] * l[1] + inv[r][2] * l[2]);
    for &k in &members {
        let [dx, dy, dz] = rel(k);
        let v = &mut a.v[k];
        v[0] -= w[1] * dz - w[2] * dy;
        v[1] -= w[2] * dx - w[0] * dz;
        v[2] -= w[0] * dy - w[1] * dx;
    }
    Ok(())
}

fn zero_momentum(it: &mut Interpreter, bit: u32) {
    let Some(sys) = it.sys.as_mut() else { return };
    let a = &mut sys.atoms;
    let mut p = Vec3::zeros();
    let mut m = 0.0;
    for k in 0..a.len() {
        if a.mask[k] & bit != 0 {
            p += a.v[k] * a.rmass[k];
            m += a.rmass[k];
        }
    }
    if m > 0.0 {
        let vcm = p / m;
        for k in 0..a.len() {
            if a.mask[k] & bit != 0 {
                a.v[k] -= vcm;
            }
        }
    }
}
