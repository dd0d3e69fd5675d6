//! Text formats shared by outputs and analysis (C printf-style number formatting, dump files).

pub mod dump_text;
