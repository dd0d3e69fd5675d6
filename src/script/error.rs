//! Errors of the script layer: lines, quotes, `$` substitution and formulas.
//! Messages use LAMMPS's own wording (`src/input.cpp`, `src/variable.cpp`) so users can grep for them;
//! every error carries a byte offset into the line it was found in (the original, pre-substitution line).

use crate::script::formula::FormulaError;

/// An error found while splitting, substituting or tokenising one input line.
///
/// `offset` is a byte offset into the original (comment-stripped, pre-substitution) line;
/// [`crate::script::reader::LogicalLine::loc`] turns it into a file line and column.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum ScriptError {
    /// `input.cpp`, `nextword`: a quote without its match.
    #[error("Unbalanced quotes in input line")]
    UnbalancedQuotes { offset: usize },
    /// `input.cpp`, `nextword`: `"abc"def`.
    #[error("Input line quote not followed by white-space")]
    QuoteNotFollowedBySpace { offset: usize },
    /// `input.cpp`, `substitute`: `${name` without `}`.
    #[error("Invalid variable name")]
    InvalidVariableName { offset: usize },
    /// `input.cpp`, `substitute`: `$(` without its matching `)`.
    #[error("Invalid immediate variable")]
    InvalidImmediateVariable { offset: usize },
    /// `input.cpp`, `substitute`: the `:%fmt` suffix of `$(expr:%fmt)` is not `%[0-9 ]*\.[0-9]+[efgEFG]`.
    #[error("Incorrect conversion in format string")]
    IncorrectFormat { offset: usize },
    /// `input.cpp`, `substitute`: the resolver does not know the variable (or it was deleted by `next`).
    #[error("Substitution for illegal variable {name}")]
    IllegalVariable { name: String, offset: usize },
    /// A formula error inside `$(...)`; the offset is already shifted into the line.
    #[error("{source}")]
    Formula {
        #[source]
        source: FormulaError,
        offset: usize,
    },
    /// Any other message a resolver wants to report at a position (interpreter-defined).
    #[error("{message}")]
    Other { message: String, offset: usize },
}

impl ScriptError {
    /// Byte offset into the original line where the error is reported.
    pub fn offset(&self) -> usize {
        match self {
            ScriptError::UnbalancedQuotes { offset }
            | ScriptError::QuoteNotFollowedBySpace { offset }
            | ScriptError::InvalidVariableName { offset }
            | ScriptError::InvalidImmediateVariable { offset }
            | ScriptError::IncorrectFormat { offset }
            | ScriptError::IllegalVariable { offset, .. }
            | ScriptError::Formula { offset, .. }
            | ScriptError::Other { offset, .. } => *offset,
        }
    }

    /// Wraps a formula error found in the expression of `$(expr)` whose `$` is at `dollar`.
    /// The expression text starts two bytes later (after `$(`).
    pub fn from_immediate(source: FormulaError, dollar: usize) -> ScriptError {
        let offset = dollar + 2 + source.offset();
        ScriptError::Formula { source, offset }
    }
}
