//! Exact time: decimal text <-> `i64` nanoseconds, never through a float.
//!
//! A stamp such as `1305031102.175304` seconds becomes `1305031102175304000` ns exactly, and is
//! written back as the shortest decimal with the same value. Text with more precision than 1 ns,
//! or beyond the `i64` range (about ±292 years around the epoch), is an error, not a rounding.
//!
//! ```
//! use quat_io::time::{parse_ns, write_ns, TimeUnit};
//! let t = parse_ns(b"1305031102.1753040", TimeUnit::S).unwrap();
//! assert_eq!(t, 1_305_031_102_175_304_000);
//! let mut s = Vec::new();
//! write_ns(t, TimeUnit::S, &mut s);
//! assert_eq!(s, b"1305031102.175304");
//! ```

use quat_core::Vocab;
use std::fmt;

quat_core::vocab! {
    /// The unit of a time column. The one owner of the unit names (`s`, `ms`, `us`, `ns`).
    pub enum TimeUnit("time_unit", "time unit") {
        /// Seconds (TUM, KITTI times, generic CSV default).
        S = "s",
        /// Milliseconds.
        Ms = "ms",
        /// Microseconds (PX4).
        Us = "us",
        /// Nanoseconds (EuRoC, ROS).
        Ns = "ns",
    }
}

impl TimeUnit {
    /// Decimal digits between the unit and a nanosecond (9 for seconds, 0 for nanoseconds).
    pub fn digits(self) -> u32 {
        match self {
            TimeUnit::S => 9,
            TimeUnit::Ms => 6,
            TimeUnit::Us => 3,
            TimeUnit::Ns => 0,
        }
    }

    /// Nanoseconds per unit.
    pub fn ns(self) -> i64 {
        10i64.pow(self.digits())
    }
}

impl fmt::Display for TimeUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a time field was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeError {
    /// Not a decimal number.
    NotANumber,
    /// `nan` or `inf`.
    NotFinite,
    /// Digits below 1 ns that are not zero.
    TooPrecise,
    /// Beyond `i64` nanoseconds.
    Overflow,
}

impl fmt::Display for TimeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TimeError::NotANumber => "is not a number",
            TimeError::NotFinite => "is not a finite time",
            TimeError::TooPrecise => "has more precision than 1 ns",
            TimeError::Overflow => "overflows int64 nanoseconds",
        })
    }
}

/// Parses a decimal (`[+-]digits[.digits][e[+-]digits]`) in `unit` into exact nanoseconds.
pub fn parse_ns(text: &[u8], unit: TimeUnit) -> Result<i64, TimeError> {
    plain(text, unit).unwrap_or_else(|| general(text, unit))
}

/// The common case in one pass: at most 18 digits, an optional point, no exponent; `None`
/// sends anything else to [`general`].
#[inline]
fn plain(text: &[u8], unit: TimeUnit) -> Option<Result<i64, TimeError>> {
    let (neg, body) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let (mut acc, mut digits, mut frac, mut dot) = (0u64, 0u32, 0u32, false);
    for &c in body {
        match c {
            b'0'..=b'9' if digits == 18 => return None,
            b'0'..=b'9' => {
                acc = acc * 10 + u64::from(c - b'0');
                digits += 1;
                frac += u32::from(dot);
            }
            b'.' if !dot => dot = true,
            _ => return None,
        }
    }
    if digits == 0 {
        return None;
    }
    let d = unit.digits();
    let v = if frac <= d {
        u128::from(acc) * 10u128.pow(d - frac)
    } else {
        let drop = 10u64.pow(frac - d);
        if acc % drop != 0 {
            return Some(Err(TimeError::TooPrecise));
        }
        u128::from(acc / drop)
    };
    Some(signed(v, neg))
}

/// `v` with its sign, if it fits in `i64`.
fn signed(v: u128, neg: bool) -> Result<i64, TimeError> {
    let limit = if neg {
        i64::MIN.unsigned_abs() as u128
    } else {
        i64::MAX as u128
    };
    if v > limit {
        return Err(TimeError::Overflow);
    }
    Ok(if neg {
        (v as i128).wrapping_neg() as i64
    } else {
        v as i64
    })
}

/// Any decimal, exponents and long digit strings included.
fn general(text: &[u8], unit: TimeUnit) -> Result<i64, TimeError> {
    let (neg, body) = match text.first() {
        Some(b'-') => (true, &text[1..]),
        Some(b'+') => (false, &text[1..]),
        _ => (false, text),
    };
    let (mant, exp) = match body.iter().position(|&c| c == b'e' || c == b'E') {
        Some(k) => (&body[..k], parse_exponent(&body[k + 1..])?),
        None => (body, 0i64),
    };
    let (int, frac) = match mant.iter().position(|&c| c == b'.') {
        Some(k) => (&mant[..k], &mant[k + 1..]),
        None => (mant, &mant[..0]),
    };
    let digits_ok = |s: &[u8]| s.iter().all(u8::is_ascii_digit);
    if int.len() + frac.len() == 0 || !digits_ok(int) || !digits_ok(frac) {
        let word = body.to_ascii_lowercase();
        return Err(match word.as_slice() {
            b"nan" | b"inf" | b"infinity" => TimeError::NotFinite,
            _ => TimeError::NotANumber,
        });
    }
    // value = D * 10^e, D the digits without leading or trailing zeros.
    let all = int.iter().chain(frac);
    let lead = all.clone().take_while(|&&c| c == b'0').count();
    let total = int.len() + frac.len();
    if lead == total {
        return Ok(0);
    }
    let trail = int
        .iter()
        .chain(frac)
        .rev()
        .take_while(|&&c| c == b'0')
        .count();
    let scale = exp - frac.len() as i64 + trail as i64 + unit.digits() as i64;
    if scale < 0 {
        return Err(TimeError::TooPrecise);
    }
    let sig = total - lead - trail;
    if sig as i64 + scale > 19 {
        return Err(TimeError::Overflow);
    }
    let mut d: u128 = 0;
    for &c in all.skip(lead).take(sig) {
        d = d * 10 + u128::from(c - b'0');
    }
    signed(d * 10u128.pow(scale as u32), neg)
}

/// An exponent's digits, saturated far beyond any representable time.
fn parse_exponent(s: &[u8]) -> Result<i64, TimeError> {
    let (neg, digits) = match s.first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return Err(TimeError::NotANumber);
    }
    let e = digits
        .iter()
        .fold(0i64, |e, &c| (e * 10 + i64::from(c - b'0')).min(1 << 40));
    Ok(if neg { -e } else { e })
}

/// Appends `ns` written in `unit` as the shortest exact decimal (`1.5`, `-0.000000001`, `12`).
pub fn write_ns(ns: i64, unit: TimeUnit, out: &mut Vec<u8>) {
    if ns < 0 {
        out.push(b'-');
    }
    let a = ns.unsigned_abs();
    let per = unit.ns() as u64;
    let (ip, fp) = (a / per, a % per);
    out.extend_from_slice(itoa::Buffer::new().format(ip).as_bytes());
    if fp != 0 {
        let mut digits = [b'0'; 9];
        let width = unit.digits() as usize;
        let mut v = fp;
        for k in (0..width).rev() {
            digits[k] = b'0' + (v % 10) as u8;
            v /= 10;
        }
        let used = width
            - digits[..width]
                .iter()
                .rev()
                .take_while(|&&c| c == b'0')
                .count();
        out.push(b'.');
        out.extend_from_slice(&digits[..used]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use TimeError::{NotFinite, Overflow, TooPrecise};
    use TimeUnit::{Ms, Ns, Us, S};

    fn ns(text: &str, unit: TimeUnit) -> Result<i64, TimeError> {
        parse_ns(text.as_bytes(), unit)
    }

    fn s(ns: i64, unit: TimeUnit) -> String {
        let mut v = Vec::new();
        write_ns(ns, unit, &mut v);
        String::from_utf8(v).unwrap()
    }

    #[test]
    fn parses_exactly() {
        assert_eq!(ns("0.000000001", S), Ok(1));
        assert_eq!(ns("-1.5", S), Ok(-1_500_000_000));
        assert_eq!(ns("1.5e3", Ms), Ok(1_500_000_000));
        assert_eq!(ns("1000e-3", Ns), Ok(1));
        assert_eq!(ns("12.5", Us), Ok(12_500));
        assert_eq!(ns("0.0", S), Ok(0));
        assert_eq!(ns("5.", S), Ok(5_000_000_000));
        assert_eq!(ns(".5", S), Ok(500_000_000));
        assert_eq!(ns("1.0000000010000", S), Ok(1_000_000_001));
    }

    #[test]
    fn int64_edges() {
        assert_eq!(ns("9223372036854775807", Ns), Ok(i64::MAX));
        assert_eq!(ns("-9223372036854775808", Ns), Ok(i64::MIN));
        assert_eq!(ns("9223372036854775808", Ns), Err(Overflow));
        assert_eq!(ns("-9223372036854775809", Ns), Err(Overflow));
        assert_eq!(ns("9223372036.854775807", S), Ok(i64::MAX));
        assert_eq!(ns("9223372036.854775808", S), Err(Overflow));
        assert_eq!(ns("1e300", S), Err(Overflow));
        assert_eq!(ns("1e99999999999999999999", S), Err(Overflow));
        assert_eq!(ns("0e99999999999999999999", S), Ok(0));
        assert_eq!(s(i64::MAX, S), "9223372036.854775807");
        assert_eq!(s(i64::MIN, S), "-9223372036.854775808");
        assert_eq!(s(i64::MIN, Ns), "-9223372036854775808");
    }

    #[test]
    fn both_paths_agree() {
        // Found by fuzzing: more than 19 digits overflowed the one-pass accumulator.
        assert_eq!(ns("-9223372036.854775037208", S), Err(TooPrecise));
        assert_eq!(ns("-92233723372036.854775808", Ms), Err(TooPrecise));
        assert_eq!(ns("99999999999999999999999", Ns), Err(Overflow));
        let long = "000000000000000001.5"; // 19 digits: the general path only
        assert!(plain(long.as_bytes(), S).is_none());
        assert_eq!(parse_ns(long.as_bytes(), S), Ok(1_500_000_000));
        for s in [
            "1305031102.175304",
            "-0.5",
            "1.000000000",
            "12",
            "-9223372036",
            "0.1234567891",
        ] {
            for &u in TimeUnit::ALL {
                assert_eq!(
                    plain(s.as_bytes(), u).unwrap(),
                    general(s.as_bytes(), u),
                    "{s} {u}"
                );
            }
        }
    }

    #[test]
    fn refuses() {
        assert_eq!(ns("1.0000000001", S), Err(TooPrecise));
        assert_eq!(ns("1.5", Ns), Err(TooPrecise));
        assert_eq!(ns("nan", S), Err(NotFinite));
        assert_eq!(ns("-Infinity", S), Err(NotFinite));
        for bad in [
            &b""[..],
            b".",
            b"-",
            b"1.2.3",
            b"1e",
            b"e5",
            b"0x10",
            b"1 2",
            b"1,5",
        ] {
            assert_eq!(parse_ns(bad, S), Err(TimeError::NotANumber), "{bad:?}");
        }
    }

    #[test]
    fn writes_shortest() {
        assert_eq!(s(1_500_000_000, S), "1.5");
        assert_eq!(s(-1, S), "-0.000000001");
        assert_eq!(s(12_000, Us), "12");
        assert_eq!(s(12_500, Us), "12.5");
        assert_eq!(s(0, Ms), "0");
    }
}
