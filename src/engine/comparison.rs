//! The comparison operators of LAMMPS's scripts where a value is tested against another (`fix halt`,
//! `dump_modify thresh`): `<`, `<=`, `>`, `>=`, `==`, `!=` and `|^` (exactly one of the two is non-zero).
//! Each user says how a NaN compares: `holds` is the test as written, false for any ordering of a NaN.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    /// `|^`: exactly one of the two is non-zero.
    Xor,
}

impl Comparison {
    pub fn parse(w: &str) -> Option<Comparison> {
        Some(match w {
            "<" => Comparison::Lt,
            "<=" => Comparison::Le,
            ">" => Comparison::Gt,
            ">=" => Comparison::Ge,
            "==" => Comparison::Eq,
            "!=" => Comparison::Ne,
            "|^" => Comparison::Xor,
            _ => return None,
        })
    }

    /// The operator as a deck writes it.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Lt => "<",
            Comparison::Le => "<=",
            Comparison::Gt => ">",
            Comparison::Ge => ">=",
            Comparison::Eq => "==",
            Comparison::Ne => "!=",
            Comparison::Xor => "|^",
        }
    }

    /// Whether `x op value` holds (`FixHalt::end_of_step`'s tests, each the negation of its early return).
    pub fn holds(self, x: f64, value: f64) -> bool {
        match self {
            Comparison::Lt => x < value,
            Comparison::Le => x <= value,
            Comparison::Gt => x > value,
            Comparison::Ge => x >= value,
            Comparison::Eq => x == value,
            Comparison::Ne => x != value,
            Comparison::Xor => (x == 0.0) != (value == 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xor_holds_when_exactly_one_side_is_zero() {
        assert!(Comparison::Xor.holds(0.0, 1.0));
        assert!(!Comparison::Xor.holds(2.0, 1.0));
        assert!(!Comparison::Xor.holds(0.0, 0.0));
    }

    #[test]
    fn every_symbol_parses_back() {
        for c in [Comparison::Lt, Comparison::Le, Comparison::Gt, Comparison::Ge, Comparison::Eq, Comparison::Ne, Comparison::Xor] {
            assert_eq!(Comparison::parse(c.symbol()), Some(c));
        }
    }
}
