//! Floats in text: correctly rounded parsing (fast-float2) and shortest round-trip writing (ryu).
//!
//! `write_f64(x)` is the shortest decimal that `parse_f64` reads back as the same `x`, bit for bit
//! (`0.1`, `1.0`, `1e-7`, `-0.0`); non-finite values are written `nan`, `inf`, `-inf`.

/// Parses a decimal float, correctly rounded (`nan`, `inf`, `infinity` accepted, any case).
#[inline]
pub fn parse_f64(text: &[u8]) -> Option<f64> {
    fast_float2::parse(text).ok()
}

/// Appends the shortest round-trip decimal of `x`.
#[inline]
pub fn write_f64(x: f64, out: &mut Vec<u8>) {
    if x.is_finite() {
        out.extend_from_slice(ryu::Buffer::new().format_finite(x).as_bytes());
    } else if x.is_nan() {
        out.extend_from_slice(b"nan");
    } else if x > 0.0 {
        out.extend_from_slice(b"inf");
    } else {
        out.extend_from_slice(b"-inf");
    }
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
