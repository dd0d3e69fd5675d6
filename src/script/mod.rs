//! The LAMMPS input language: logical lines, comments, quotes, `$` substitution, words with spans, formulas.
//! Knows no physics. Mirrors `src/input.cpp` and `src/variable.cpp` of LAMMPS.

pub mod error;
pub mod line;
pub mod reader;
pub mod formula;
pub mod eval;
pub mod random;
pub mod boolean;
