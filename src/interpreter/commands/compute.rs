//! `compute ID group style ...` and `uncompute` for the global scalars of `engine::compute`
//! (`src/compute.cpp`, `modify.cpp`): ke, erotate/sphere, reduce.

use crate::engine::compute::{AtomAttr, Compute, ComputeKind, ReduceMode};
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

pub const COMPUTE_STYLES: &[&str] = &["erotate/sphere", "ke", "reduce"];

/// `compute_modify ID keyword value ...` (`Compute::modify_params`): `extra/dof N` (alias `extra`) and
/// `dynamic/dof yes|no` (alias `dynamic`). They matter to a temperature, which here is thermo's `thermo_temp`
/// (temp, ke, press); the user computes (ke, erotate/sphere, reduce) accept them and have no dof to change, as
/// in LAMMPS.
pub fn compute_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(3)?;
    let id = a.word(1);
    let temp = id == "thermo_temp";
    // LAMMPS creates thermo_temp, thermo_press and thermo_pe with the box.
    let known = temp || id == "thermo_press" || id == "thermo_pe" || it.computes.iter().any(|c| c.id == id);
    if !known || it.sys.is_none() {
        return Err(DeckError::illegal("Could not find compute_modify ID").at_word(1));
    }
    let mut i = 2;
    while i < a.len() {
        if !a.has(i + 1) {
            return Err(DeckError::illegal("Illegal compute_modify command").at_word(i));
        }
        match a.word(i) {
            "extra" | "extra/dof" => {
                let extra = a.num(i + 1)?;
                if let (true, Some(sys)) = (temp, it.sys.as_mut()) {
                    sys.temp_dof.extra = extra;
                }
            }
            "dynamic" | "dynamic/dof" => {
                let dynamic = match a.word(i + 1) {
                    "yes" => true,
                    "no" => false,
                    _ => return Err(DeckError::illegal("Illegal compute_modify command").at_word(i + 1)),
                };
                if let (true, Some(sys)) = (temp, it.sys.as_mut()) {
                    sys.temp_dof.dynamic = dynamic;
                }
            }
            _ => return Err(DeckError::illegal("Illegal compute_modify command").at_word(i)),
        }
        i += 2;
    }
    Ok(())
}

pub fn compute(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    a.require(4)?;
    let Some(sys) = it.sys.as_ref() else {
        return Err(DeckError::illegal("Compute command before simulation box is defined").at_word(0));
    };
    let id = a.word(1).to_string();
    if it.computes.iter().any(|c| c.id == id) {
        return Err(DeckError::illegal(format!("Reuse of compute ID '{}'", id)).at_word(1));
    }
    let group = a.word(2).to_string();
    let groupbit = sys.group_bit(&group).ok_or_else(|| DeckError::illegal("Could not find compute group ID").at_word(2))?;
    let kind = match a.word(3) {
        "ke" | "erotate/sphere" => {
            if a.len() != 4 {
                return Err(DeckError::illegal(format!("Illegal compute {} command", a.word(3))).at_word(4));
            }
            if a.word(3) == "ke" {
                ComputeKind::Ke
            } else {
                ComputeKind::ErotateSphere
            }
        }
        "reduce" => {
            a.require(6)?;
            let mode = ReduceMode::from_name(a.word(4)).ok_or_else(|| DeckError::illegal("Illegal compute reduce command").at_word(4))?;
            if a.len() > 6 {
                return Err(DeckError::unsupported("compute reduce with more than one input (a vector)").at_word(6));
            }
            let attr = AtomAttr::from_name(a.word(5)).ok_or_else(|| {
                DeckError::unsupported(format!("compute reduce input {}", a.word(5))).at_word(5).with_help("sablier reduces x y z vx vy vz fx fy fz")
            })?;
            ComputeKind::Reduce { mode, attr }
        }
        other => {
            let mut e = DeckError::unsupported(format!("compute style {}", other)).at_word(3);
            e = e.with_help(format!("sablier implements compute {}", COMPUTE_STYLES.join(", ")));
            return Err(e);
        }
    };
    it.computes.push(Compute { id, group, groupbit, kind });
    Ok(())
}

pub fn uncompute(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(a.illegal(1));
    }
    let n = it.computes.len();
    it.computes.retain(|c| c.id != a.word(1));
    if it.computes.len() == n {
        return Err(DeckError::illegal("Could not find compute ID to delete").at_word(1));
    }
    Ok(())
}
