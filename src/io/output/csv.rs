//! CSV text of the table: every float in its shortest form that reads back to the same
//! bits (zmij's Schubfach; `std::fmt` prints the same digits, some ten times slower), whole
//! numbers as integers (`0`, `1`, `100`, as `std::fmt` prints them), `NaN`, `inf`, `-inf`.

/// Appends `v` as CSV text: parsing it gives back `v` exactly (every NaN as `NaN`).
#[inline]
pub fn push_f64(buf: &mut Vec<u8>, v: f64, digits: &mut zmij::Buffer) {
    if v.to_bits() == 0 {
        buf.push(b'0');
        return;
    }
    // Whole numbers below 2^53 are exact as integers; -0.0 is left to zmij ("-0.0").
    if v.fract() == 0.0 && v.abs() < 9.007_199_254_740_992e15 && v != 0.0 {
        let mut int = itoa::Buffer::new();
        buf.extend_from_slice(int.format(v as i64).as_bytes());
        return;
    }
    buf.extend_from_slice(digits.format(v).as_bytes());
}

/// Appends the header line (with newline).
pub fn push_header(buf: &mut Vec<u8>, names: &[String]) {
    buf.extend_from_slice(names.join(",").as_bytes());
    buf.push(b'\n');
}

/// Appends the rows of `block` (`ncols` values each), one line each.
pub fn push_rows(buf: &mut Vec<u8>, block: &[f64], ncols: usize) {
    let mut digits = zmij::Buffer::new();
    for row in block.chunks_exact(ncols) {
        for (i, &v) in row.iter().enumerate() {
            if i > 0 {
                buf.push(b',');
            }
            push_f64(buf, v, &mut digits);
        }
        buf.push(b'\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(v: f64) -> String {
        let mut b = Vec::new();
        push_f64(&mut b, v, &mut zmij::Buffer::new());
        String::from_utf8(b).unwrap()
    }

    #[test]
    fn every_value_reads_back_to_its_bits() {
        // A spread of magnitudes, signs, subnormals and values std::fmt writes long.
        let mut x = 0x0123_4567_89ab_cdefu64;
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -3.0,
            0.1,
            1e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            9.007_199_254_740_992e15,
            9.007_199_254_740_993e15,
            -2.5e22,
            19.98,
        ];
        for _ in 0..100_000 {
            // xorshift: bit patterns over the whole f64 range.
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push(f64::from_bits(x));
        }
        for v in values {
            let t = text(v);
            let back: f64 = t.parse().unwrap();
            if v.is_nan() {
                assert!(back.is_nan(), "{t}");
            } else {
                assert_eq!(back.to_bits(), v.to_bits(), "{v:e} written {t}");
            }
        }
        assert_eq!(text(f64::INFINITY), "inf");
        assert_eq!(text(f64::NEG_INFINITY), "-inf");
        assert_eq!(text(f64::NAN), "NaN");
        // Whole numbers as std::fmt prints them.
        assert_eq!(text(0.0), "0");
        assert_eq!(text(1.0), "1");
        assert_eq!(text(-100.0), "-100");
    }
}
