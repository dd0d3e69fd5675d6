//! `fix_modify ID keyword value ...` (`Modify::modify_fix`, `Fix::modify_params`): the keywords every fix takes
//! (`energy`, `virial`, `respa`, `dynamic/dof`) with LAMMPS 29Sep2021's checks of which fixes tally what. No fix
//! a granular deck uses tallies a virial (`virial_global_flag`, `virial_peratom_flag` are 0 in fix wall/gran,
//! wall/gran/region, setforce, aveforce, gravity, ...), so `virial yes` is LAMMPS's error for each and `virial no`
//! changes nothing.

use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

pub fn fix_modify(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() < 3 {
        return Err(DeckError::illegal("Illegal fix_modify command").at_word(a.len().min(2)));
    }
    let id = a.word(1);
    let style = match it.sys.as_ref().and_then(|s| s.fixes.iter().find(|f| f.id == id)) {
        Some(f) => f.kind.style(),
        None if it.prints.iter().any(|p| p.id == id) => "print",
        None => return Err(DeckError::illegal("Could not find fix_modify ID").at_word(1)),
    };
    // `respa_level_support` and `energy_global_flag` of the fixes sablier has.
    let respa = matches!(style, "setforce" | "aveforce" | "gravity" | "viscous");
    let energy = style == "gravity";
    let illegal = |k: usize| DeckError::illegal("Illegal fix_modify command").at_word(k);
    let mut i = 2;
    while i < a.len() {
        if !a.has(i + 1) {
            return Err(illegal(i));
        }
        let yes = match a.word(i + 1) {
            "yes" => Some(true),
            "no" => Some(false),
            _ => None,
        };
        match a.word(i) {
            "dynamic/dof" => {
                yes.ok_or_else(|| illegal(i + 1))?;
            }
            "virial" => {
                if yes.ok_or_else(|| illegal(i + 1))? {
                    return Err(illegal(i).with_help(format!("fix {} tallies no virial in LAMMPS 29Sep2021 (only fix_modify ... virial no is accepted)", style)));
                }
            }
            "energy" => match yes.ok_or_else(|| illegal(i + 1))? {
                true if energy => return Err(DeckError::unsupported("fix_modify energy yes of fix gravity (its potential energy in thermo's pe)").at_word(i)),
                true => return Err(illegal(i)),
                false => {}
            },
            "respa" => {
                if !respa || a.int(i + 1)? < 0 {
                    return Err(illegal(i));
                }
            }
            // FixNH::modify_param.
            "temp" if style == "nph/sphere" => super::nph::modify_temp(it, id, a, i + 1)?,
            "press" if style == "nph/sphere" => super::nph::modify_press(it, id, a, i + 1)?,
            _ => return Err(illegal(i)),
        }
        i += 2;
    }
    Ok(())
}
