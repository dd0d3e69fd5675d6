//! Text formats shared by outputs and analysis (C printf-style number formatting, data and dump files).

pub mod cfmt;
pub mod data_file;
pub mod dump_text;
pub mod restart;
