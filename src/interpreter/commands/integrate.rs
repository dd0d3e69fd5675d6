//! The integrator and its step counter: `run_style` (`Update::create_integrate`) and `reset_timestep`
//! (`Update::reset_timestep`, `Output::reset_timestep`).

use crate::engine::fixes::FixKind;
use crate::interpreter::args::Args;
use crate::interpreter::error::DeckError;
use crate::interpreter::Interpreter;

/// `run_style verlet` is the one integrator sablier has (and LAMMPS's default); Verlet takes no arguments and
/// ignores any it is given.
pub fn run_style(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if it.sys.is_none() {
        return Err(DeckError::illegal("Run_style command before simulation box is defined").at_word(0));
    }
    a.require(2)?;
    match a.word(1) {
        "verlet" => Ok(()),
        s @ ("respa" | "respa/omp" | "verlet/split" | "verlet/kk" | "verlet/intel") => Err(DeckError::unsupported(format!("run_style {}", s)).at_word(1).with_help("sablier integrates with verlet only")),
        _ => Err(DeckError::illegal("Illegal integrate style").at_word(1)),
    }
}

/// `reset_timestep N`: the step becomes N and the elapsed time keeps its value (LAMMPS moves `atimestep` to N
/// without folding in the steps since the last run's end). Dumps, restarts and thermo then fall due at multiples
/// of their period from N; a dump already written at step N is not written again at the next run's setup, as
/// LAMMPS's `last_dump` remembers it. Refused while a time-dependent fix (pour) is defined, as in 2021.
pub fn reset_timestep(it: &mut Interpreter, a: &Args) -> Result<(), DeckError> {
    if a.len() != 2 {
        return Err(DeckError::illegal("Illegal reset_timestep command").at_word(a.len().min(2)));
    }
    let step = a.int(1)?;
    if step < 0 {
        return Err(DeckError::illegal("Timestep must be >= 0").at_word(1));
    }
    let Some(sys) = it.sys.as_mut() else {
        return Err(DeckError::unsupported("reset_timestep before the simulation box is defined").at_word(0).with_help("move reset_timestep after create_box or read_data"));
    };
    if sys.fixes.iter().any(|f| matches!(f.kind, FixKind::Pour(_))) {
        return Err(DeckError::illegal("Cannot reset timestep with a time-dependent fix defined").at_word(0));
    }
    let note = format!("reset_timestep {step}: the step counter restarts at {step}; the elapsed time goes on");
    sys.step = step;
    sys.atimestep = step;
    it.plan.notes.push(note);
    // No compute is current after the counter moved (`invoked_* = -1`): formulas between runs must say so.
    it.invoked = Default::default();
    Ok(())
}
