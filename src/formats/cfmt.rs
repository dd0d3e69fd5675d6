//! C printf formatting of single numbers, byte-identical to glibc, plus the `{}` default of the
//! {fmt} library (shortest round-trip digits) that LAMMPS's `write_data` uses.
//! LAMMPS counterparts: every `fprintf`/`snprintf` of `dump custom`, `thermo`, `$(…:%fmt)`, and `fmt::format("{}")`.
//!
//! Built on Rust's `{:.*e}` / `{:.*}`, which are exact (correctly rounded, ties to even on the
//! exact binary value) just like glibc's printf; only the layout rules of C are added here.

use std::fmt::Write as _;

/// A malformed or unsupported conversion specification, or values that do not fit a template.
#[derive(thiserror::Error, Debug, Clone, PartialEq, Eq)]
pub enum FormatError {
    #[error("invalid conversion specification `{0}`")]
    BadSpec(String),
    #[error("format `{template}` has {specs} conversions but {values} values were given")]
    ValueCount { template: String, specs: usize, values: usize },
    #[error("conversion `{spec}` cannot print a floating-point value")]
    FloatForInteger { spec: String },
}

/// One value for [`format_line`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Int(i64),
    Float(f64),
}

/// A parsed `%[flags][width][.prec][length]conv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Spec {
    left: bool,
    plus: bool,
    space: bool,
    zero: bool,
    alt: bool,
    width: usize,
    precision: Option<usize>,
    conv: u8,
}

/// Parses one conversion starting at `s[0] == '%'`; returns it and the bytes consumed.
fn parse_spec(s: &str) -> Result<(Spec, usize), FormatError> {
    let b = s.as_bytes();
    let bad = || FormatError::BadSpec(s.to_string());
    if b.first() != Some(&b'%') {
        return Err(bad());
    }
    let mut spec = Spec { left: false, plus: false, space: false, zero: false, alt: false, width: 0, precision: None, conv: 0 };
    let mut i = 1;
    while let Some(&c) = b.get(i) {
        match c {
            b'-' => spec.left = true,
            b'+' => spec.plus = true,
            b' ' => spec.space = true,
            b'0' => spec.zero = true,
            b'#' => spec.alt = true,
            _ => break,
        }
        i += 1;
    }
    let digits = |i: &mut usize| -> Result<usize, FormatError> {
        let mut n: usize = 0;
        while let Some(&c) = b.get(*i) {
            if !c.is_ascii_digit() {
                break;
            }
            // glibc refuses absurd widths too; cap to keep allocation bounded on any input.
            n = n.checked_mul(10).and_then(|n| n.checked_add((c - b'0') as usize)).filter(|&n| n <= 100_000).ok_or_else(bad)?;
            *i += 1;
        }
        Ok(n)
    };
    spec.width = digits(&mut i)?;
    if b.get(i) == Some(&b'.') {
        i += 1;
        spec.precision = Some(digits(&mut i)?);
    }
    // Length modifiers change nothing for our two value types (`%lf`, `%ld`, `%lld`, `%Lg`).
    while let Some(&c) = b.get(i) {
        if matches!(c, b'l' | b'L' | b'h' | b'q' | b'j' | b'z' | b't') {
            i += 1;
        } else {
            break;
        }
    }
    match b.get(i) {
        Some(&c) if b"eEfFgGdi".contains(&c) => {
            spec.conv = c;
            Ok((spec, i + 1))
        }
        _ => Err(bad()),
    }
}

/// Parses a string that must be exactly one conversion of one of the `allowed` kinds.
fn whole_spec(s: &str, allowed: &[u8]) -> Result<Spec, FormatError> {
    let (spec, used) = parse_spec(s)?;
    if used != s.len() || !allowed.contains(&spec.conv) {
        return Err(FormatError::BadSpec(s.to_string()));
    }
    Ok(spec)
}

/// Formats `v` with one floating-point conversion `%[flags][width][.prec](e|E|f|F|g|G)`, as glibc does
/// (`inf`, `-nan`, `+0.000000e+00`, …). Length modifiers `l`/`L` are accepted and ignored.
pub fn format_f64(spec: &str, v: f64) -> Result<String, FormatError> {
    let s = whole_spec(spec, b"eEfFgG")?;
    Ok(float(&s, v))
}

/// Formats `v` with one integer conversion `%[flags][width][.prec](d|i)`, also `%ld`, `%lld`.
pub fn format_i64(spec: &str, v: i64) -> Result<String, FormatError> {
    let s = whole_spec(spec, b"di")?;
    Ok(int(&s, v))
}

/// One conversion parsed once, for writing many values into a buffer (a dump's column): the same bytes as
/// `format_f64` / `format_i64`, without parsing the specification or allocating per value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Conv(Spec);

impl Conv {
    /// A floating-point conversion (`%e`, `%f`, `%g` and their variants).
    pub fn float(spec: &str) -> Result<Conv, FormatError> {
        whole_spec(spec, b"eEfFgG").map(Conv)
    }
    /// An integer conversion (`%d`, `%i`).
    pub fn int(spec: &str) -> Result<Conv, FormatError> {
        whole_spec(spec, b"di").map(Conv)
    }
    /// Appends `v` formatted (a float conversion).
    pub fn push_f64(&self, out: &mut String, v: f64) {
        float_into(&self.0, v, out);
    }
    /// Appends `v` formatted (an integer conversion).
    pub fn push_i64(&self, out: &mut String, v: i64) {
        let s = &self.0;
        if s.width == 0 && s.precision.is_none() && !s.plus && !s.space {
            let _ = write!(out, "{v}");
        } else {
            out.push_str(&int(s, v));
        }
    }
}

/// `%.{precision}g`, e.g. `g(x, 6)` is C's `%g` of dumps and `g(x, 15)` the `%.15g` of `${eq}`.
pub fn g(v: f64, precision: usize) -> String {
    let s = Spec { left: false, plus: false, space: false, zero: false, alt: false, width: 0, precision: Some(precision), conv: b'g' };
    float(&s, v)
}

/// Applies a printf template (literal text, `%%`, and conversions) to `values` in order, as
/// `dump_modify format line` does. Integers are accepted by float conversions (converted exactly as
/// C's `(double)` cast); floats given to `%d` are refused rather than printing C's garbage.
pub fn format_line(template: &str, values: &[Value]) -> Result<String, FormatError> {
    let mut out = String::with_capacity(template.len() + 16 * values.len());
    let mut rest = template;
    let mut n = 0;
    let count_err = |specs: usize| FormatError::ValueCount { template: template.to_string(), specs, values: values.len() };
    while let Some(p) = rest.find('%') {
        out.push_str(&rest[..p]);
        rest = &rest[p..];
        if rest.starts_with("%%") {
            out.push('%');
            rest = &rest[2..];
            continue;
        }
        let (spec, used) = parse_spec(rest)?;
        let text = &rest[..used];
        let Some(value) = values.get(n) else {
            return Err(count_err(n + 1 + count_specs(&rest[used..])));
        };
        match (spec.conv, *value) {
            (b'd' | b'i', Value::Int(i)) => out.push_str(&int(&spec, i)),
            (b'd' | b'i', Value::Float(_)) => return Err(FormatError::FloatForInteger { spec: text.to_string() }),
            (_, Value::Int(i)) => out.push_str(&float(&spec, i as f64)),
            (_, Value::Float(x)) => out.push_str(&float(&spec, x)),
        }
        n += 1;
        rest = &rest[used..];
    }
    out.push_str(rest);
    if n != values.len() {
        return Err(count_err(n));
    }
    Ok(out)
}

/// Number of conversions in a template tail (for error messages only; stops at the first bad one).
fn count_specs(mut rest: &str) -> usize {
    let mut n = 0;
    while let Some(p) = rest.find('%') {
        rest = &rest[p..];
        if rest.starts_with("%%") {
            rest = &rest[2..];
            continue;
        }
        match parse_spec(rest) {
            Ok((_, used)) => {
                n += 1;
                rest = &rest[used..];
            }
            Err(_) => break,
        }
    }
    n
}

/// Decimal exponent of the first significant digit of `a > 0`, before any rounding to a precision
/// (the shortest round-trip digits never cross a power of ten the value itself does not reach).
fn exponent_of(a: f64) -> i32 {
    let mut s = format!("{:e}", a);
    if s.split_once('e').map(|(m, _)| m.chars().filter(|c| c.is_ascii_digit()).count()).unwrap_or(0) >= 17 {
        // Seventeen digits can be a tie between two round-tripping strings (an exact ...5 in the 18th
        // place); {fmt} then takes the correctly rounded (half-even) one, as `{:.16e}` does, while
        // Rust's shortest mode may round up (-0.13223648071289062 vs ...063, seen in write_data).
        s = format!("{:.16e}", a);
    }
    s.split_once('e').and_then(|(_, e)| e.parse().ok()).unwrap_or(0)
}

fn push_exponent(out: &mut String, e: i32, upper: bool) {
    out.push(if upper { 'E' } else { 'e' });
    out.push(if e < 0 { '-' } else { '+' });
    // C prints at least two exponent digits.
    let _ = write!(out, "{:02}", e.unsigned_abs());
}

/// A fixed buffer for one `{:.*e}` conversion, so that the common conversions allocate nothing.
struct Digits {
    buf: [u8; 64],
    len: usize,
}

impl std::fmt::Write for Digits {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        let end = self.len + s.len();
        if end > self.buf.len() {
            return Err(std::fmt::Error);
        }
        self.buf[self.len..end].copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

/// `float` appended to `out`; without a width (every dump and thermo default) straight into `out`.
fn float_into(s: &Spec, v: f64, out: &mut String) {
    let a = v.abs();
    if s.width != 0 || !a.is_finite() || s.conv.eq_ignore_ascii_case(&b'f') {
        out.push_str(&float(s, v));
        return;
    }
    out.push_str(sign_of(s, v));
    exp_or_general(s, a, out);
}

/// The sign C prints before a number: `-` for negative values (-0 and -nan included), else `+` or a blank
/// when the flags ask for one.
fn sign_of(s: &Spec, v: f64) -> &'static str {
    if v.is_sign_negative() {
        "-"
    } else if s.plus {
        "+"
    } else if s.space {
        " "
    } else {
        ""
    }
}

/// The body (no sign, no padding) of `%e` or `%g` for a finite `a >= 0`, from one exact `{:.*e}` conversion,
/// written to a stack buffer when it fits (precision up to ~50) so that the common conversions allocate
/// nothing. `%g`'s fixed form has the same digits as its `%e` form (both round the value at the same decimal
/// place, 10^(X-P+1); when rounding carries to 10^X both give 10^X), so the point is placed in those digits.
fn exp_or_general(s: &Spec, a: f64, out: &mut String) {
    let prec = s.precision.unwrap_or(6);
    let general = s.conv.eq_ignore_ascii_case(&b'g');
    let digits_prec = if general { prec.max(1) - 1 } else { prec };
    let mut d = Digits { buf: [0; 64], len: 0 };
    let spilled;
    let text: &str = if write!(d, "{:.*e}", digits_prec, a).is_ok() {
        // `{:.*e}` writes ASCII.
        std::str::from_utf8(&d.buf[..d.len]).unwrap_or("0e0")
    } else {
        spilled = format!("{:.*e}", digits_prec, a);
        &spilled
    };
    let (m, e) = text.split_once('e').unwrap_or((text, "0"));
    let x: i32 = e.parse().unwrap_or(0);
    let upper = s.conv.is_ascii_uppercase();
    if !general {
        out.push_str(m);
        if s.alt && prec == 0 {
            out.push('.');
        }
        push_exponent(out, x, upper);
        return;
    }
    // C99 7.21.6.1: P = precision (0 means 1); X = exponent of the %e form with P-1 digits.
    let p = prec.max(1) as i64;
    if (x as i64) < p && x >= -4 {
        // Fixed: the P digits of m with the point after the (X+1)-th, or "0." and -X-1 zeros before them.
        let (lead, rest) = m.split_at(1);
        let rest = rest.strip_prefix('.').unwrap_or(rest);
        if x >= 0 {
            let (int_rest, frac) = rest.split_at((x as usize).min(rest.len()));
            out.push_str(lead);
            out.push_str(int_rest);
            let frac = if s.alt { frac } else { frac.trim_end_matches('0') };
            if s.alt || !frac.is_empty() {
                out.push('.');
                out.push_str(frac);
            }
        } else {
            // The leading digit of a value below 1 is not zero, so the fraction never trims to nothing.
            out.push_str("0.");
            out.extend(std::iter::repeat_n('0', (-x - 1) as usize));
            out.push_str(lead);
            out.push_str(if s.alt { rest } else { rest.trim_end_matches('0') });
        }
    } else if s.alt && x as i64 == p && exponent_of(a) as i64 == p - 1 {
        // glibc quirk, reproduced: with `#`, when rounding carries a value just below 10^P up to 10^P
        // (999999.5 at `%#g`), glibc prints the mantissa as a bare `1.` ("1.e+06").
        out.push_str("1.");
        push_exponent(out, x, upper);
    } else {
        if s.alt {
            out.push_str(m);
            if !m.contains('.') {
                out.push('.');
            }
        } else if m.contains('.') {
            out.push_str(m.trim_end_matches('0').trim_end_matches('.'));
        } else {
            out.push_str(m);
        }
        push_exponent(out, x, upper);
    }
}

fn float(s: &Spec, v: f64) -> String {
    let upper = s.conv.is_ascii_uppercase();
    let sign = sign_of(s, v);
    let a = v.abs();
    if !a.is_finite() {
        let body = match (a.is_nan(), upper) {
            (true, false) => "nan",
            (true, true) => "NAN",
            (false, false) => "inf",
            (false, true) => "INF",
        };
        // glibc ignores the `0` flag for inf/nan: it pads with blanks.
        return pad(sign, body, s.width, s.left, false);
    }
    let mut body = String::new();
    if s.conv.eq_ignore_ascii_case(&b'f') {
        let prec = s.precision.unwrap_or(6);
        let _ = write!(body, "{:.*}", prec, a);
        if s.alt && prec == 0 {
            body.push('.');
        }
    } else {
        exp_or_general(s, a, &mut body);
    }
    pad(sign, &body, s.width, s.left, s.zero)
}

fn int(s: &Spec, v: i64) -> String {
    let sign = if v < 0 {
        "-"
    } else if s.plus {
        "+"
    } else if s.space {
        " "
    } else {
        ""
    };
    let mut digits = v.unsigned_abs().to_string();
    if let Some(p) = s.precision {
        // C: the precision is the minimum number of digits; `%.0d` of 0 prints nothing.
        if p == 0 && v == 0 {
            digits.clear();
        }
        if digits.len() < p {
            digits.insert_str(0, &"0".repeat(p - digits.len()));
        }
    }
    // With a precision the `0` flag is ignored for integers.
    pad(sign, &digits, s.width, s.left, s.zero && s.precision.is_none())
}

fn pad(sign: &str, body: &str, width: usize, left: bool, zero: bool) -> String {
    let len = sign.len() + body.len();
    if len >= width {
        return format!("{sign}{body}");
    }
    let fill = width - len;
    if left {
        format!("{sign}{body}{}", " ".repeat(fill))
    } else if zero {
        format!("{sign}{}{body}", "0".repeat(fill))
    } else {
        format!("{}{sign}{body}", " ".repeat(fill))
    }
}

/// The `{}` default of the {fmt} library for a double, as LAMMPS's `write_data` prints it:
/// the shortest digits that round-trip, in fixed notation when the decimal exponent of the
/// first digit is in [-4, 16), else in exponent notation with a sign and at least two exponent
/// digits (`-8.45006e-18`, `0.0020000000000000013`, `1e+16`). Integral values have no `.0`;
/// `-0.0` is `-0`; non-finite values are `inf`, `-inf`, `nan`, `-nan`.
pub fn shortest(v: f64) -> String {
    let sign = if v.is_sign_negative() { "-" } else { "" };
    let a = v.abs();
    if a.is_nan() {
        return format!("{sign}nan");
    }
    if a.is_infinite() {
        return format!("{sign}inf");
    }
    // Rust's `{:e}` without precision gives the shortest round-trip digits (like Dragonbox).
    let mut s = format!("{:e}", a);
    // The shortest digit count n can be met by two strings when the exact value is a tie at digit n + 1
    // (…3125 → …312 or …313); {fmt} (LAMMPS's write_data) takes the correctly rounded, half-even one, as
    // `{:.(n-1)e}` does, while Rust's shortest mode may round up. The correctly rounded n digits are the
    // closest n-digit string, so they round-trip whenever any does.
    let n = s.split_once('e').map(|(m, _)| m.chars().filter(|c| c.is_ascii_digit()).count()).unwrap_or(1);
    let rounded = format!("{:.*e}", n.saturating_sub(1), a);
    if rounded.parse::<f64>().ok() == Some(a) {
        s = rounded;
    }
    let (m, e) = match s.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (s.as_str(), 0),
    };
    let digits: String = m.chars().filter(|c| c.is_ascii_digit()).collect();
    let mut out = String::from(sign);
    if !(-4..16).contains(&e) {
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        push_exponent(&mut out, e, false);
    } else if e < 0 {
        out.push_str("0.");
        out.push_str(&"0".repeat((-e - 1) as usize));
        out.push_str(&digits);
    } else {
        let int_len = e as usize + 1;
        if digits.len() <= int_len {
            out.push_str(&digits);
            out.push_str(&"0".repeat(int_len - digits.len()));
        } else {
            out.push_str(&digits[..int_len]);
            out.push('.');
            out.push_str(&digits[int_len..]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lammps_examples() {
        // `Input::substitute` (verified with lmp): `$(1/3)` at `%.20g`.
        assert_eq!(format_f64("%.20g", 1.0 / 3.0).unwrap(), "0.33333333333333331483");
        // `DumpCustom`: `%g` columns and `%-1.16e` box bounds.
        assert_eq!(g(-8.45006e-18, 6), "-8.45006e-18");
        assert_eq!(format_f64("%-1.16e", -0.06).unwrap(), "-5.9999999999999998e-02");
        // `Thermo` (29Sep2021): `%12.8g` and `%8d` columns.
        assert_eq!(format_f64("%12.8g", 0.001152).unwrap(), "    0.001152");
        assert_eq!(format_i64("%8d", 0).unwrap(), "       0");
        // `WriteData`: {fmt}'s shortest round-trip form.
        assert_eq!(shortest(-8.45006e-18), "-8.45006e-18");
        assert_eq!(shortest(0.0020000000000000013), "0.0020000000000000013");
    }

    #[test]
    fn flags_and_specials() {
        assert_eq!(format_f64("%+.2e", 0.0).unwrap(), "+0.00e+00");
        assert_eq!(format_f64("% f", 1.5).unwrap(), " 1.500000");
        assert_eq!(format_f64("%010.3f", -3.14159).unwrap(), "-00003.142");
        assert_eq!(format_f64("%-8.1f", 2.25).unwrap(), "2.2     ");
        assert_eq!(format_f64("%#.0f", 3.0).unwrap(), "3.");
        assert_eq!(format_f64("%#g", 1.0).unwrap(), "1.00000");
        // glibc's carry quirk (checked with glibc 2.36 snprintf): 999999.5 -> "1.e+06", 1e6 -> "1.00000e+06".
        assert_eq!(format_f64("%#g", 999999.5).unwrap(), "1.e+06");
        assert_eq!(format_f64("%#g", 1e6).unwrap(), "1.00000e+06");
        assert_eq!(format_f64("%#.3g", 9996.0).unwrap(), "1.00e+04");
        assert_eq!(format_f64("%05f", f64::INFINITY).unwrap(), "  inf");
        assert_eq!(format_f64("%f", -f64::NAN).unwrap(), "-nan");
        assert_eq!(format_f64("%E", f64::NEG_INFINITY).unwrap(), "-INF");
        assert_eq!(format_f64("%G", 1e-10).unwrap(), "1E-10");
        assert_eq!(format_f64("%g", 100000.0).unwrap(), "100000");
        assert_eq!(format_f64("%g", 1000000.0).unwrap(), "1e+06");
        assert_eq!(format_f64("%g", 0.0001).unwrap(), "0.0001");
        assert_eq!(format_f64("%.0g", 0.0).unwrap(), "0");
        assert_eq!(format_f64("%lf", 1.0).unwrap(), "1.000000");
        assert_eq!(format_f64("%e", 1e300 * 10.0).unwrap(), "1.000000e+301");
        assert_eq!(format_f64("%e", 5e-324).unwrap(), "4.940656e-324");
    }

    #[test]
    fn integers() {
        assert_eq!(format_i64("%-5d|", 3), Err(FormatError::BadSpec("%-5d|".into())));
        assert_eq!(format_i64("%-5d", 3).unwrap(), "3    ");
        assert_eq!(format_i64("%05d", -42).unwrap(), "-0042");
        assert_eq!(format_i64("%+d", 7).unwrap(), "+7");
        assert_eq!(format_i64("%.3d", 7).unwrap(), "007");
        assert_eq!(format_i64("%08.3d", 7).unwrap(), "     007");
        assert_eq!(format_i64("%.0d", 0).unwrap(), "");
        assert_eq!(format_i64("%ld", i64::MIN).unwrap(), "-9223372036854775808");
        assert_eq!(format_i64("%lld", 12).unwrap(), "12");
    }

    #[test]
    fn bad_specs() {
        for s in ["", "%", "%q", "%.3", "g", "%*d", "%.3f ", "%s", "%99999999999f"] {
            assert!(format_f64(s, 1.0).is_err(), "{s}");
        }
        assert!(format_i64("%f", 1).is_err());
    }

    #[test]
    fn templates() {
        let v = [Value::Int(7), Value::Int(1), Value::Float(0.5)];
        assert_eq!(format_line("%d %d %.17g 100%%", &v).unwrap(), "7 1 0.5 100%");
        assert_eq!(format_line("%d %g %g", &v).unwrap(), "7 1 0.5");
        assert!(matches!(format_line("%d %d", &v), Err(FormatError::ValueCount { specs: 2, values: 3, .. })));
        assert!(matches!(format_line("%d %d %g %g", &v), Err(FormatError::ValueCount { specs: 4, values: 3, .. })));
        assert!(format_line("%d", &[Value::Float(1.0)]).is_err());
    }

    #[test]
    fn shortest_layout() {
        assert_eq!(shortest(0.0), "0");
        assert_eq!(shortest(-0.0), "-0");
        assert_eq!(shortest(100.0), "100");
        assert_eq!(shortest(1e15), "1000000000000000");
        assert_eq!(shortest(1e16), "1e+16");
        assert_eq!(shortest(0.0001), "0.0001");
        assert_eq!(shortest(0.00001), "1e-05");
        assert_eq!(shortest(1.5e300), "1.5e+300");
        assert_eq!(shortest(0.1), "0.1");
        // Exact ties one digit beyond the shortest length: {fmt} (LAMMPS's write_data) keeps the even digit.
        assert_eq!(shortest(-0.132236480712890625), "-0.13223648071289062");
        assert_eq!(shortest(-0.076465606689453125), "-0.07646560668945312");
        assert_eq!(shortest(1.0344619750976562), "1.0344619750976562");
        assert_eq!(shortest(1.9099999999999997), "1.9099999999999997");
        // An exact tie in the 18th digit: {fmt} (LAMMPS's write_data) keeps the even digit.
        assert_eq!(shortest(-0.132236480712890625), "-0.13223648071289062");
        assert_eq!(shortest(1.0344619750976562), "1.0344619750976562");
        assert_eq!(shortest(-f64::NAN), "-nan");
        assert_eq!(shortest(f64::INFINITY), "inf");
    }

    /// `Conv` and `format_f64` (one `{:.*e}` conversion per `%e`/`%g`, into a stack buffer when it fits) against
    /// glibc's own `snprintf`, the printf LAMMPS calls, on 20,000 values per conversion: random bit patterns over the whole finite range,
    /// decimal fractions, values next to powers of ten (where %g switches notation and rounding carries) and
    /// halfway cases, both signs and zeros.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[test]
    fn conv_matches_glibc_snprintf() {
        use std::ffi::{c_char, c_int, CString};
        extern "C" {
            fn snprintf(buf: *mut c_char, n: usize, fmt: *const c_char, ...) -> c_int;
        }
        let glibc = |spec: &str, v: f64| -> String {
            let f = CString::new(spec).unwrap();
            let mut buf = vec![0u8; 512];
            // SAFETY: the buffer holds 512 bytes, the format takes one double.
            let n = unsafe { snprintf(buf.as_mut_ptr() as *mut c_char, buf.len(), f.as_ptr(), v) };
            buf.truncate(n as usize);
            String::from_utf8(buf).unwrap()
        };
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut values = vec![0.0, -0.0, 1.0, 0.5, 9.5, 99.5, 999999.5, 0.0001, 0.00001, 1e16, 1e17, 123456789.0];
        for _ in 0..5000 {
            let bits = next();
            let v = f64::from_bits(bits);
            if v.is_finite() {
                values.push(v);
            }
            values.push((next() % 2_000_001) as f64 / 1000.0 - 1000.0);
            let p = 10f64.powi((next() % 40) as i32 - 20);
            let ulps = (next() % 5) as i64 - 2;
            values.push(f64::from_bits((p.to_bits() as i64 + ulps) as u64));
            values.push((9.5 + (next() % 1000) as f64) * 10f64.powi((next() % 20) as i32 - 10));
        }
        let specs = [
            "%g", "%.17g", "%.15g", "%.3g", "%.1g", "%.0g", "%#g", "%#.17g", "%#.3g", "%G", "%+g", "% g", "%e", "%.16e", "%-1.16e", "%.0e", "%#.0e", "%E", "%.3e", "%+.5e",
            // widths, zero padding and precisions past the stack buffer (the padded and spilled paths)
            "%12.4e", "%-14g", "%014.6g", "%+20.17g", "% 8.3G", "%#12.0e", "%.45g", "%.60e", "%#.50g", "%.3f", "%12.6f", "%#.0f",
        ];
        let mut out = String::new();
        for spec in specs {
            let c = Conv::float(spec).unwrap();
            for &v in &values {
                out.clear();
                c.push_f64(&mut out, v);
                let want = glibc(spec, v);
                assert_eq!(out, want, "{spec} of {v:e} ({:#x})", v.to_bits());
                assert_eq!(format_f64(spec, v).unwrap(), want, "format_f64 {spec} of {v:e}");
            }
        }
        for spec in ["%d", "%5d", "%-5d", "%+d", "%.3d", "%i"] {
            let c = Conv::int(spec).unwrap();
            for v in [0i64, 1, -1, 42, -42, 123456, i64::MAX, i64::MIN] {
                out.clear();
                c.push_i64(&mut out, v);
                let f = CString::new(spec.replace('d', "lld").replace('i', "lli")).unwrap();
                let mut buf = vec![0u8; 64];
                // SAFETY: the buffer holds 64 bytes, the format takes one long long.
                let n = unsafe { snprintf(buf.as_mut_ptr() as *mut c_char, buf.len(), f.as_ptr(), v) };
                buf.truncate(n as usize);
                assert_eq!(out, String::from_utf8(buf).unwrap(), "{spec} of {v}");
            }
        }
    }
}
