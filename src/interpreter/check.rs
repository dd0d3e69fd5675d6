//! `sablier check`: the report of a parse-and-validate pass, as text for people and JSON for
//! scripts: every problem with its location, warnings, and the scene plan of each distinct run.

use serde::Serialize;

use super::contacts::{self, ContactReport};
use super::plan::RunPlan;
use super::Interpreter;

#[derive(Serialize, Debug)]
pub struct Problem {
    pub message: String,
    pub file: Option<String>,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub word_length: Option<usize>,
    pub help: Option<String>,
}

#[derive(Serialize, Debug)]
pub struct Report {
    pub deck: String,
    pub ok: bool,
    pub problems: Vec<Problem>,
    pub warnings: Vec<String>,
    pub overrides: Vec<String>,
    pub notes: Vec<String>,
    pub runs: Vec<RunPlan>,
    /// The contacts of every scene (each distinct one once), for scripts that want the physics only.
    pub pairs: Vec<ContactReport>,
}

impl Report {
    pub fn from_interpreter(it: &Interpreter, deck: &std::path::Path) -> Report {
        let problems = it
            .problems
            .iter()
            .map(|e| Problem {
                message: e.kind.to_string(),
                file: e.location.as_ref().map(|l| l.file.display().to_string()),
                line: e.location.as_ref().map(|l| l.line),
                column: e.location.as_ref().map(|l| l.col),
                word_length: e.location.as_ref().map(|l| l.len),
                help: e.help.clone(),
            })
            .collect::<Vec<_>>();
        Report {
            deck: deck.display().to_string(),
            ok: problems.is_empty(),
            problems,
            warnings: it.warnings.clone(),
            overrides: it.plan.overrides_applied.clone(),
            notes: it.plan.notes.clone(),
            runs: it.plan.runs.clone(),
            pairs: distinct_contacts(&it.plan.runs),
        }
    }

    pub fn text(&self) -> String {
        let mut s = format!("deck: {}\n", self.deck);
        if self.problems.is_empty() {
            s += "verdict: no unsupported commands or errors found\n";
        } else {
            s += &format!("verdict: {} problem(s)\n", self.problems.len());
            for p in &self.problems {
                s += &format!(
                    "  {}:{}:{}: {}\n",
                    p.file.clone().unwrap_or_default(),
                    p.line.unwrap_or(0),
                    p.column.unwrap_or(0),
                    p.message
                );
            }
        }
        for w in &self.warnings {
            s += &format!("warning: {}\n", w);
        }
        for o in &self.overrides {
            s += &format!("override: {}\n", o);
        }
        for n in &self.notes {
            s += &format!("note: {}\n", n);
        }
        for (k, r) in self.runs.iter().enumerate() {
            s += &format!(
                "scene {} ({} run command(s), {} steps): {} atoms, {} types, boundary {}, dt {}, skin {}\n",
                k + 1,
                r.count,
                r.steps,
                r.atoms,
                r.types,
                r.boundary,
                r.timestep,
                r.skin
            );
            for p in &r.pairs {
                s += &format!("  pair {}: {} [{}]\n", p.types, p.terms, p.source);
            }
            for f in &r.fixes {
                s += &format!("  {}\n", f);
            }
            for o in &r.outputs {
                s += &format!("  output: {}\n", o);
            }
            for c in &r.contacts {
                s += &contacts::describe(c);
            }
            if !r.left_out.is_empty() {
                s += &format!("  left out: {}\n", r.left_out.join(", "));
            }
        }
        s
    }
}

fn distinct_contacts(runs: &[RunPlan]) -> Vec<ContactReport> {
    let mut out: Vec<ContactReport> = Vec::new();
    for c in runs.iter().flat_map(|r| &r.contacts) {
        if !out.contains(c) {
            out.push(c.clone());
        }
    }
    out
}
