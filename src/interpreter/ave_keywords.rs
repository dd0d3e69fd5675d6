//! The optional keywords the averaging fixes share (`file`, `ave`, `start`, `mode`, `overwrite`, `format`,
//! `title1..3`), parsed once. LAMMPS parses them separately in `FixAveTime::options`, `FixAveHisto::options` and
//! `FixAveChunk::FixAveChunk`, and the three lists differ; `AveFix` keeps those differences. Each fix still
//! parses its own keywords (`off`, `kind`, `beyond`, `norm`, `bias`, `adof`, `cdof`) around this.

use crate::engine::fixes::sampling::Ave;
use crate::formats::cfmt;

use super::args::Args;
use super::error::DeckError;

/// Which fix the keywords belong to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AveFix {
    Time,
    Histo,
    Chunk,
}

impl AveFix {
    fn illegal(self) -> &'static str {
        match self {
            AveFix::Time => "Illegal fix ave/time command",
            AveFix::Histo => "Illegal fix ave/histo command",
            AveFix::Chunk => "Illegal fix ave/chunk command",
        }
    }

    /// `start` and `mode`: ave/chunk has neither (it samples per-atom values, from step 0's epoch on).
    fn has_start_and_mode(self) -> bool {
        self != AveFix::Chunk
    }

    /// `format`: fix ave/histo writes its bins with a fixed format and has no such keyword.
    fn has_format(self) -> bool {
        self != AveFix::Histo
    }
}

/// The values of the shared keywords; the defaults are LAMMPS's.
#[derive(Clone, Debug)]
pub struct AveKeywords {
    pub ave: Ave,
    pub start: i64,
    pub vector_mode: bool,
    /// The file name and the word it came from.
    pub file: Option<(String, usize)>,
    pub overwrite: bool,
    pub format: String,
    pub titles: [Option<String>; 3],
}

impl Default for AveKeywords {
    fn default() -> AveKeywords {
        AveKeywords { ave: Ave::One, start: 0, vector_mode: false, file: None, overwrite: false, format: " %g".to_string(), titles: [None, None, None] }
    }
}

impl AveKeywords {
    /// Parses the keyword at word `i` when it is one of `fix`'s shared keywords: the number of words it took, or
    /// None for a word this parser does not know (the fix's own keyword, or its "Illegal" error).
    pub fn parse(&mut self, fix: AveFix, a: &Args, i: usize) -> Result<Option<usize>, DeckError> {
        let illegal = |k: usize| DeckError::illegal(fix.illegal()).at_word(k.min(a.len().saturating_sub(1)));
        let need = |n: usize| if a.has(i + n) { Ok(()) } else { Err(illegal(i)) };
        let taken = match a.word(i) {
            "file" => {
                need(1)?;
                self.file = Some((a.word(i + 1).to_string(), i + 1));
                2
            }
            "ave" => {
                need(1)?;
                self.ave = match a.word(i + 1) {
                    "one" => Ave::One,
                    "running" => Ave::Running,
                    "window" => {
                        need(2)?;
                        let n = a.int(i + 2)?;
                        if n <= 0 {
                            return Err(illegal(i + 2));
                        }
                        Ave::Window(n as usize)
                    }
                    _ => return Err(illegal(i + 1)),
                };
                if matches!(self.ave, Ave::Window(_)) {
                    3
                } else {
                    2
                }
            }
            "start" if fix.has_start_and_mode() => {
                need(1)?;
                self.start = a.int(i + 1)?;
                2
            }
            "mode" if fix.has_start_and_mode() => {
                need(1)?;
                self.vector_mode = match a.word(i + 1) {
                    "scalar" => false,
                    "vector" => true,
                    _ => return Err(illegal(i + 1)),
                };
                2
            }
            "overwrite" => {
                self.overwrite = true;
                1
            }
            "format" if fix.has_format() => {
                need(1)?;
                self.format = a.word(i + 1).to_string();
                // ave/chunk's format is checked here so a bad one is an error at its word; ave/time's is checked
                // where its file is opened.
                if fix == AveFix::Chunk {
                    cfmt::format_line(&self.format, &[cfmt::Value::Float(0.0)]).map_err(|e| DeckError::illegal(format!("Illegal fix ave/chunk format: {}", e)).at_word(i + 1))?;
                }
                2
            }
            "title1" | "title2" | "title3" => {
                // fix ave/time's message names fix ave/spatial, the fix LAMMPS copied these lines from.
                if !a.has(i + 1) {
                    let message = if fix == AveFix::Time { "Illegal fix ave/spatial command" } else { fix.illegal() };
                    return Err(DeckError::illegal(message).at_word(i));
                }
                self.titles[(a.word(i).as_bytes()[5] - b'1') as usize] = Some(a.word(i + 1).to_string());
                2
            }
            _ => return Ok(None),
        };
        Ok(Some(taken))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::line::Word;

    fn words(line: &str) -> Vec<Word> {
        line.split_whitespace().map(|t| Word { text: t.to_string(), start: 0, end: 0, quoted: false }).collect()
    }

    #[test]
    fn each_fix_takes_only_its_keywords() {
        let w = words("fix 1 all ave/chunk 1 1 1 c v_a ave window 3 start 5");
        let a = Args::new(&w);
        let mut k = AveKeywords::default();
        assert_eq!(k.parse(AveFix::Chunk, &a, 9).unwrap(), Some(3));
        assert_eq!(k.ave, Ave::Window(3));
        // ave/chunk has no `start`: the word goes back to the fix, which calls it illegal.
        assert_eq!(k.parse(AveFix::Chunk, &a, 12).unwrap(), None);
        assert_eq!(k.parse(AveFix::Time, &a, 12).unwrap(), Some(2));
        assert_eq!(k.start, 5);
        let w = words("fix 1 all ave/histo 1 1 1 0 1 2 v_a format %g");
        assert_eq!(AveKeywords::default().parse(AveFix::Histo, &Args::new(&w), 11).unwrap(), None);
    }
}
