//! NumPy's `.npy` format for `f64` arrays (little endian, C order), written and read: the keyframes,
//! evaluation times and scipy's results travel between the harness and Python in it.

use anyhow::{Context, Result, anyhow, bail};
use std::path::Path;

/// Writes `data` (row-major, `shape`) to `path`.
///
/// # Errors
/// When `data` does not fit `shape` or the file cannot be written.
pub fn write_f64(path: &Path, shape: &[usize], data: &[f64]) -> Result<()> {
    if shape.iter().product::<usize>() != data.len() {
        bail!("{}: {} values do not fill shape {shape:?}", path.display(), data.len());
    }
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape_text = if dims.len() == 1 { format!("({},)", dims[0]) } else { format!("({})", dims.join(", ")) };
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {shape_text}, }}");
    // Magic (6) + version (2) + length (2) + header, padded with spaces to a multiple of 64, '\n' last.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let len = u16::try_from(header.len()).map_err(|_| anyhow!("npy header too long"))?;
    let mut bytes = Vec::with_capacity(10 + header.len() + 8 * data.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&len.to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for x in data {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    std::fs::write(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// Reads an `f64` array: its shape and its values in row-major order.
///
/// # Errors
/// When the file cannot be read or is not a little-endian, C-order `f64` array.
pub fn read_f64(path: &Path) -> Result<(Vec<usize>, Vec<f64>)> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let bad = || anyhow!("{}: not a .npy file of f64", path.display());
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad());
    }
    let (hlen, start) = match bytes[6] {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 if bytes.len() >= 12 => (u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize, 12),
        _ => return Err(bad()),
    };
    let header = std::str::from_utf8(bytes.get(start..start + hlen).ok_or_else(bad)?)?;
    if !header.contains("'descr': '<f8'") || !header.contains("'fortran_order': False") {
        bail!("{}: expected little-endian f64 in C order, header {header}", path.display());
    }
    let open = header.find("'shape': (").ok_or_else(bad)? + "'shape': (".len();
    let close = open + header[open..].find(')').ok_or_else(bad)?;
    let shape: Vec<usize> = header[open..close]
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|e| anyhow!("{}: shape: {e}", path.display()))?;
    let body = &bytes[start + hlen..];
    let n: usize = shape.iter().product();
    if body.len() != 8 * n {
        bail!("{}: {} bytes of data for shape {shape:?}", path.display(), body.len());
    }
    let data =
        body.chunks_exact(8).map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])).collect();
    Ok((shape, data))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let dir = std::env::temp_dir().join(format!("npy-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.npy");
        let data: Vec<f64> = (0..12).map(|i| i as f64 * 0.5 - 1.0).collect();
        write_f64(&p, &[3, 4], &data).unwrap();
        let (shape, back) = read_f64(&p).unwrap();
        assert_eq!(shape, vec![3, 4]);
        assert_eq!(back, data);
        write_f64(&p, &[12], &data).unwrap();
        assert_eq!(read_f64(&p).unwrap().0, vec![12]);
        let raw = std::fs::read(&p).unwrap();
        assert_eq!((10 + usize::from(u16::from_le_bytes([raw[8], raw[9]]))) % 64, 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
