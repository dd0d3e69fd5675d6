//! One table from command name to handler (LAMMPS's command map in `src/input.cpp` plus the style
//! factories), so "Unknown command" errors and the supported list come from one place.

mod atoms;
pub(crate) mod change_box;
mod chunk;
mod balance;
mod compute;
mod create;
mod deform;
mod flow;
mod integrate;
mod nph;
mod output;
mod pair;
mod pour;
mod replicate;
mod setup;
mod fix;
mod fix_modify;

pub use setup::apply_pending;
pub use nph::resolve_measures as resolve_barostat_measures;

pub mod list;

use super::args::Args;
use super::error::{did_you_mean, DeckError, ErrorKind};
use super::lammps_names;
use super::Interpreter;
use crate::script::line::Word;

type Handler = fn(&mut Interpreter, &Args) -> Result<(), DeckError>;

/// Every command sablier understands, with its handler.
pub const COMMANDS: &[(&str, Handler)] = &[
    ("atom_modify", setup::atom_modify),
    ("atom_style", setup::atom_style),
    ("balance", balance::balance),
    ("boundary", setup::boundary),
    ("change_box", change_box::change_box),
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
    ("fix_modify", fix_modify::fix_modify),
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
    ("quit", flow::quit),
    ("read_data", setup::read_data),
    ("read_restart", super::restart::read_restart),
    ("region", setup::region),
    ("replicate", replicate::replicate),
    ("reset_timestep", integrate::reset_timestep),
    ("restart", super::restart::restart),
    ("run", super::run::run_command),
    ("run_style", integrate::run_style),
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
    ("write_dump", output::write_dump),
    ("write_restart", super::restart::write_restart),
];

pub fn dispatch(it: &mut Interpreter, words: &[Word]) -> Result<(), DeckError> {
    let args = Args::new(words);
    let name = args.command();
    if let Some((_, h)) = COMMANDS.iter().find(|(n, _)| *n == name) {
        return h(it, &args).map_err(|e| as_lammps_would_judge(e, &args));
    }
    // LAMMPS 29Sep2021 still has `box` (its tilt keyword), and refuses it once the box exists, before its words.
    if name == "box" && it.sys.is_some() {
        return Err(DeckError::illegal("Box command after simulation box is defined").at_word(0));
    }
    if matches!(name, "minimize" | "min_style" | "min_modify") {
        return Err(DeckError::unsupported(format!("Command {} (sablier has no energy minimization)", name)).at_word(0).with_help("run the minimization with `lmp` and read its result into sablier (write_data, then read_data)"));
    }
    if lammps_names::is_command(name) {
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

/// sablier's parsers refuse words they do not implement in two ways: LAMMPS's own "Unrecognized fix style" /
/// "Illegal X command" at the word, or "(not supported by sablier)" for a style. Which it is depends on whether
/// LAMMPS knows the word (its build's styles, its keywords), decided here once for every parser: a word LAMMPS
/// knows is a feature sablier lacks, a word it does not know is the error LAMMPS would give, in its words
/// (`utils::check_packages_for_style`: "Unrecognized pair style 'X'").
fn as_lammps_would_judge(e: DeckError, a: &Args) -> DeckError {
    let Some(i) = e.word.filter(|_| !e.lammps_refuses) else { return e };
    let word = a.word(i);
    let command = a.command();
    // Keywords of a fix belong to its style.
    let owner = if command == "fix" { format!("fix {}", a.word(3)) } else { command.to_string() };
    // A keyword that ends the line is more likely one missing its value, which LAMMPS refuses too, unless it
    // takes none.
    let keyword_slot = i > if command == "fix" { 3 } else { 0 } && (i + 1 < a.len() || lammps_names::takes_no_value(command, word));
    let kind = match &e.kind {
        ErrorKind::Illegal(msg) if msg.starts_with("Unrecognized fix style") && lammps_names::is_style("fix", word) => ErrorKind::Unsupported(format!("fix style {}", word)),
        ErrorKind::Illegal(msg)
            if keyword_slot
                && (msg.starts_with("Illegal ") || msg.starts_with("Unknown keyword") || msg.starts_with("Invalid attribute") || msg.starts_with("Invalid keyword"))
                && lammps_names::is_keyword(&owner, word) =>
        {
            ErrorKind::Unsupported(format!("{} keyword {}", owner, word))
        }
        ErrorKind::Unsupported(msg) => {
            // The style word of `pair_style X`, `atom_style X`, `compute ID group X`, `region ID X`, `dump ID group X N`.
            let style = match command {
                "pair_style" | "atom_style" if i == 1 => Some((&command[..command.len() - 6], command)),
                "compute" | "dump" if i == 3 => Some((command, command)),
                "region" if i == 2 && word != "delete" => Some(("region", "region")),
                _ => None,
            };
            match style {
                Some((short, table)) if msg.starts_with(&format!("{} ", command)) && !lammps_names::is_style(table, word) => {
                    ErrorKind::Illegal(format!("Unrecognized {} style '{}'", short, word))
                }
                _ => return e,
            }
        }
        _ => return e,
    };
    DeckError { kind, ..e }
}

/// LAMMPS commands sablier does not implement, in LAMMPS's order.
pub fn known_unsupported() -> Vec<&'static str> {
    let all = lammps_names::INPUT_COMMANDS.iter().chain(lammps_names::COMMAND_STYLES);
    let mut v: Vec<&str> = all.copied().filter(|n| !COMMANDS.iter().any(|(c, _)| c == n)).collect();
    v.dedup();
    v
}

/// The names of supported commands (for `--help` style listings and the README).
pub fn supported() -> Vec<&'static str> {
    COMMANDS.iter().map(|(n, _)| *n).collect()
}
