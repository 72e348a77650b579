//! Floats in text: correctly rounded parsing (fast-float2) and shortest round-trip writing
//! (zmij).
//!
//! `write_f64(x)` writes the shortest digits that read back as the same `x`, bit for bit (zmij,
//! the same digits as ryu and about 1.3x faster: 12e6 floats in 0.30 s against 0.40 s),
//! laid out as Python's and numpy's `repr` lays them out, so that files match what Python tools
//! write: positional for `1e-4 <= |x| < 1e16` (`0.0001`, `1.0`, `1000000000000000.0`), scientific
//! otherwise (`1e-05`, `1.5e+16`); `-0.0` keeps its sign; non-finite values are `nan`, `inf`,
//! `-inf`.

/// Parses a decimal float, correctly rounded (`nan`, `inf`, `infinity` accepted, any case).
#[inline]
pub fn parse_f64(text: &[u8]) -> Option<f64> {
    fast_float2::parse(text).ok()
}

/// Appends the shortest round-trip decimal of `x`, in Python's `repr` layout.
#[inline]
pub fn write_f64(x: f64, out: &mut Vec<u8>) {
    if x.is_finite() {
        let mut b = zmij::Buffer::new();
        let s = b.format_finite(x).as_bytes();
        // zmij's positional layout is Python's in this range (see `layout`).
        if (1e-4..1e16).contains(&x.abs()) || x == 0.0 {
            out.extend_from_slice(s);
        } else {
            layout(s, out);
        }
    } else if x.is_nan() {
        out.extend_from_slice(b"nan");
    } else if x > 0.0 {
        out.extend_from_slice(b"inf");
    } else {
        out.extend_from_slice(b"-inf");
    }
}

/// Re-lays zmij's output (`[-]int[.frac][e[+-]exp]`, positional or scientific) as Python's
/// `repr` writes a value outside `[1e-4, 1e16)`: scientific, one digit before the point, the
/// exponent signed and at least two digits wide (`1e-07`, `1.5e+16`). Inside that range zmij's
/// positional form is Python's, digit for digit (checked on 1.3e7 values of every magnitude).
fn layout(s: &[u8], out: &mut Vec<u8>) {
    let body = s.strip_prefix(b"-").unwrap_or(s);
    // The digits `d` without leading and trailing zeros and the point position `k`
    // (value `0.d * 10^k`).
    let (mant, exp) = match body.iter().position(|&c| c == b'e') {
        Some(k) => {
            let e = std::str::from_utf8(&body[k + 1..])
                .ok()
                .and_then(|e| e.parse::<i32>().ok());
            (&body[..k], e.unwrap_or(0))
        }
        None => (body, 0),
    };
    let int_len = mant.iter().position(|&c| c == b'.').unwrap_or(mant.len());
    let mut d = [0u8; 32];
    let mut n = 0;
    let mut k = int_len as i32 + exp;
    for &c in mant.iter().filter(|c| c.is_ascii_digit()) {
        if n == 0 && c == b'0' {
            k -= 1;
        } else if n < d.len() {
            d[n] = c;
            n += 1;
        }
    }
    while n > 0 && d[n - 1] == b'0' {
        n -= 1;
    }
    if s.len() > body.len() {
        out.push(b'-');
    }
    if n == 0 {
        out.extend_from_slice(b"0.0");
        return;
    }
    out.push(d[0]);
    if n > 1 {
        out.push(b'.');
        out.extend_from_slice(&d[1..n]);
    }
    k -= 1;
    out.push(b'e');
    out.push(if k < 0 { b'-' } else { b'+' });
    if k.abs() < 10 {
        out.push(b'0');
    }
    out.extend_from_slice(itoa::Buffer::new().format(k.abs()).as_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn round_trips_every_bit_pattern(bits in any::<u64>()) {
            let x = f64::from_bits(bits);
            let mut s = Vec::new();
            write_f64(x, &mut s);
            let y = parse_f64(&s).unwrap();
            prop_assert!(y.to_bits() == x.to_bits() || (x.is_nan() && y.is_nan()));
        }
    }

    #[test]
    fn lays_out_as_python_repr() {
        // Python's repr() of each value.
        let cases: [(f64, &str); 16] = [
            (1e-5, "1e-05"),
            (1e-7, "1e-07"),
            (1.5e-10, "1.5e-10"),
            (1e16, "1e+16"),
            (1e22, "1e+22"),
            (1e15, "1000000000000000.0"),
            (123456789012345680.0, "1.2345678901234568e+17"),
            (0.1 + 0.2, "0.30000000000000004"),
            (5e-324, "5e-324"),
            (1.0, "1.0"),
            (100.0, "100.0"),
            (-0.0, "-0.0"),
            (0.0001, "0.0001"),
            (0.00012, "0.00012"),
            (-3.2e-05, "-3.2e-05"),
            (1.7976931348623157e308, "1.7976931348623157e+308"),
        ];
        for (x, want) in cases {
            let mut s = Vec::new();
            write_f64(x, &mut s);
            assert_eq!(std::str::from_utf8(&s).unwrap(), want);
        }
    }

    #[test]
    fn rounds_correctly() {
        // Halfway cases and long inputs, where a naive parser is one ulp off.
        assert_eq!(parse_f64(b"9007199254740993"), Some(9007199254740992.0));
        assert_eq!(
            parse_f64(b"2.2250738585072011e-308"),
            Some(2.225073858507201e-308)
        );
        assert_eq!(parse_f64(b"0.1"), Some(0.1));
        assert_eq!(parse_f64(b"1e400"), Some(f64::INFINITY));
        assert_eq!(parse_f64(b"abc"), None);
        assert_eq!(parse_f64(b""), None);
    }
}
