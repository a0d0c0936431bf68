//! NumPy `.npy` (format 1.0, 2.0 when the header is longer than 64 KiB) holding a
//! one-dimensional structured array: one record per row, one little-endian float64 field
//! per column, named as the CSV header names it. `numpy.load` reads it in one call (and
//! memory-maps it with `mmap_mode="r"`); `pandas.DataFrame(numpy.load(path))` and
//! `polars.from_numpy(numpy.load(path))` make a frame of it.
//! Format: <https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html>.

/// The file's header (magic, version, length, dict, padding) for `rows` records of `names`.
pub fn header(names: &[String], rows: u64) -> Vec<u8> {
    let mut dict = String::from("{'descr': [");
    for (i, n) in names.iter().enumerate() {
        if i > 0 {
            dict.push_str(", ");
        }
        dict.push_str("('");
        for c in n.chars() {
            // A Python string literal: the quote and backslash escaped.
            if c == '\'' || c == '\\' {
                dict.push('\\');
            }
            dict.push(c);
        }
        dict.push_str("', '<f8')");
    }
    dict.push_str(&format!(
        "], 'fortran_order': False, 'shape': ({rows},), }}"
    ));
    // The whole header, newline included, is padded with spaces to a multiple of 64 bytes.
    let v1 = 10 + dict.len() < 65_536 - 64;
    let prefix = if v1 { 10 } else { 12 };
    let total = (prefix + dict.len() + 1).div_ceil(64) * 64;
    let len = total - prefix;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY");
    if v1 {
        out.extend_from_slice(&[1, 0]);
        out.extend_from_slice(&(len as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&[2, 0]);
        out.extend_from_slice(&(len as u32).to_le_bytes());
    }
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

/// Writes the records of `block` (row after row, as the table holds them).
pub fn write_rows<W: std::io::Write + ?Sized>(out: &mut W, block: &[f64]) -> std::io::Result<()> {
    if cfg!(target_endian = "little") {
        // The values' own bytes are the file's: no copy.
        out.write_all(bytemuck::cast_slice(block))
    } else {
        let bytes: Vec<u8> = block.iter().flat_map(|v| v.to_le_bytes()).collect();
        out.write_all(&bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_aligned_and_names_are_python_literals() {
        let names: Vec<String> = ["t", "it's", "a\\b"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let h = header(&names, 12);
        assert_eq!(h.len() % 64, 0);
        assert_eq!(&h[..8], b"\x93NUMPY\x01\x00");
        assert_eq!(u16::from_le_bytes([h[8], h[9]]) as usize, h.len() - 10);
        let text = std::str::from_utf8(&h[10..]).unwrap();
        assert!(text.starts_with(
            "{'descr': [('t', '<f8'), ('it\\'s', '<f8'), ('a\\\\b', '<f8')], 'fortran_order': False, 'shape': (12,), }"
        ));
        assert!(text.ends_with(" \n"));
    }
}
