//! One table from command name to handler (LAMMPS's command map in `src/input.cpp` plus the style
//! factories), so "Unknown command" errors and the supported list come from one place.

mod atoms;
mod balance;
mod compute;
mod create;
mod flow;
mod output;
mod pair;
mod pour;
mod replicate;
mod setup;
mod fix;

pub use setup::apply_pending;

pub mod list;

use super::args::Args;
use super::error::{did_you_mean, DeckError, ErrorKind};
use super::Interpreter;
use crate::script::line::Word;

type Handler = fn(&mut Interpreter, &Args) -> Result<(), DeckError>;

/// Every command sablier understands, with its handler.
pub const COMMANDS: &[(&str, Handler)] = &[
    ("atom_modify", setup::atom_modify),
    ("atom_style", setup::atom_style),
    ("balance", balance::balance),
    ("boundary", setup::boundary),
    ("comm_modify", setup::comm_modify),
    ("comm_style", balance::comm_style),
    ("compute", compute::compute),
    ("compute_modify", compute::compute_modify),
    ("create_atoms", create::create_atoms),
    ("create_box", create::create_box),
    ("delete_atoms", create::delete_atoms),
    ("dimension", setup::dimension),
    ("displace_atoms", atoms::displace_atoms),
    ("dump", output::dump),
    ("dump_modify", output::dump_modify),
    ("echo", flow::echo),
    ("fix", fix::fix),
    ("group", setup::group),
    ("if", flow::if_command),
    ("include", flow::include),
    ("jump", flow::jump),
    ("label", flow::label),
    ("lattice", create::lattice),
    ("log", flow::log),
    ("neigh_modify", setup::neigh_modify),
    ("neighbor", setup::neighbor),
    ("newton", setup::newton),
    ("next", flow::next),
    ("pair_coeff", pair::pair_coeff),
    ("pair_style", pair::pair_style),
    ("print", flow::print),
    ("processors", setup::processors),
    ("read_data", setup::read_data),
    ("read_restart", super::restart::read_restart),
    ("region", setup::region),
    ("replicate", replicate::replicate),
    ("restart", super::restart::restart),
    ("run", super::run::run_command),
    ("set", atoms::set),
    ("shell", flow::shell),
    ("thermo", output::thermo),
    ("thermo_modify", output::thermo_modify),
    ("thermo_style", output::thermo_style),
    ("timer", output::timer),
    ("timestep", setup::timestep),
    ("uncompute", compute::uncompute),
    ("undump", output::undump),
    ("unfix", fix::unfix),
    ("units", setup::units),
    ("variable", flow::variable),
    ("velocity", atoms::velocity),
    ("write_data", output::write_data),
    ("write_restart", super::restart::write_restart),
];

/// LAMMPS commands we know exist but do not implement: a clearer error than "Unknown command".
const KNOWN_UNSUPPORTED: &[&str] = &[
    "angle_coeff", "angle_style", "atom_style", "balance", "bond_coeff", "bond_style", "change_box", "clear",
    "create_bonds", "delete_bonds", "dielectric", "dihedral_style", "fix_modify", "group2ndx", "improper_style",
    "kspace_style", "mass", "min_style", "minimize", "molecule", "partition", "plugin", "python", "quit", "read_dump",
    "rerun", "reset_timestep", "run_style", "special_bonds", "suffix", "write_coeff", "write_dump",
];

pub fn dispatch(it: &mut Interpreter, words: &[Word]) -> Result<(), DeckError> {
    let args = Args::new(words);
    let name = args.command();
    if let Some((_, h)) = COMMANDS.iter().find(|(n, _)| *n == name) {
        return h(it, &args);
    }
    if KNOWN_UNSUPPORTED.contains(&name) {
        return Err(DeckError::unsupported(format!("Command {}", name)).at_word(0).with_help("this LAMMPS command is not implemented by sablier yet; run this deck with `lmp`"));
    }
    // LAMMPS prints the whole line after "Unknown command:".
    let whole = words.iter().map(|w| w.text.as_str()).collect::<Vec<_>>().join(" ");
    let mut e = DeckError::new(ErrorKind::UnknownCommand(whole)).at_word(0);
    if let Some(h) = did_you_mean(name, COMMANDS.iter().map(|(n, _)| *n)) {
        e = e.with_help(h);
    } else if words.len() == 1 && name.len() <= 2 {
        e = e.with_help("a lone short word often is the first letters of a command split over two lines (e.g. `f` + `ix ...` = `fix ...`)");
    }
    Err(e)
}

/// The names of supported commands (for `--help` style listings and the README).
pub fn supported() -> Vec<&'static str> {
    COMMANDS.iter().map(|(n, _)| *n).collect()
}
