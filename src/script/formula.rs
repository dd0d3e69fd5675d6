//! Equal-style formulas (placeholder, grammar follows).

/// An error in a formula, with a byte offset into the formula string.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
#[error("{message}")]
pub struct FormulaError {
    pub message: String,
    pub offset: usize,
}

impl FormulaError {
    pub fn offset(&self) -> usize {
        self.offset
    }
}
