//! `replicate nx ny nz [bbox]` (`src/replicate.cpp`): grows the box and copies the atoms through the engine's
//! `replicate`, with LAMMPS's checks and screen text. `bbox` only changes how LAMMPS's processes search for
//! their atoms, not the result, so it is accepted.

use crate::engine::fixes::FixKind;
use crate::engine::replicate::replicate as replicate_atoms;
use crate::formats::cfmt;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

pub fn replicate(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Replicate command before simulation box is defined").at_word(0));
    }
    if a.len() < 4 || a.len() > 5 || (a.len() == 5 && a.word(4) != "bbox") {
        return Err(a.illegal(a.len().min(4)));
    }
    let mut n = [0usize; 3];
    for k in 0..3 {
        let v = a.int(1 + k)?;
        if v <= 0 {
            return Err(a.illegal(1 + k));
        }
        n[k] = v as usize;
    }
    let sys = it.sys.as_ref().expect("checked above");
    if sys.domain.dimension == 2 && n[2] != 1 {
        return Err(DeckError::illegal("Cannot replicate 2d simulation in z dimension").at_word(3));
    }
    // Fixes that keep per-atom state (fix move's original positions, wall contact history) and the pair
    // style's contact history after a run make LAMMPS refuse.
    let stores = sys.fixes.iter().any(|f| !matches!(f.kind, FixKind::NveSphere(_) | FixKind::Gravity(_)))
        || (sys.pair.as_ref().is_some_and(|p| p.use_history || p.layout.extra_len() > 0) && !sys.neighbor.list.is_empty());
    if stores {
        return Err(DeckError::illegal("Cannot replicate with fixes that store atom quantities").at_word(0));
    }
    if (0..3).any(|k| n[k] > 1 && !sys.domain.periodic(k)) {
        it.warn("Replicating in a non-periodic dimension");
    }
    let start = std::time::Instant::now();
    let sys = it.sys.as_mut().expect("checked above");
    let (atoms, domain) = replicate_atoms(&sys.atoms, &sys.domain, n).map_err(|e| DeckError::illegal(e.to_string()).at_word(0))?;
    sys.atoms = atoms;
    sys.domain = domain;
    sys.natoms_read = sys.atoms.len();
    let (lo, hi) = (sys.domain.lo, sys.domain.hi);
    let g = |v: f64| cfmt::format_f64("%#.8g", v).unwrap_or_else(|_| v.to_string());
    let mut msg = String::from("Replicating atoms ...\n");
    msg += &format!("  orthogonal box = ({} {} {}) to ({} {} {})\n", g(lo[0]), g(lo[1]), g(lo[2]), g(hi[0]), g(hi[1]), g(hi[2]));
    msg += "  1 by 1 by 1 MPI processor grid\n";
    msg += &format!("  {} atoms\n", sys.atoms.len());
    msg += &format!("  replicate CPU = {:.3} seconds\n", start.elapsed().as_secs_f64());
    it.console.message(&msg);
    Ok(())
}
