//! Output files: atomic writes and CSV tables.

use std::path::Path;

/// Write a file atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&tmp, data)?;
    std::fs::rename(&tmp, path)
}

/// A CSV table: a header of `columns`, then one line per row; the columns in `integers` are
/// written as plain numbers (counts), the others with ten significant digits.
pub fn csv<const N: usize>(columns: &[&str; N], rows: &[[f64; N]], integers: &[usize]) -> String {
    let mut s = columns.join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if integers.contains(&i) {
                    format!("{v}")
                } else {
                    format!("{v:.9e}")
                }
            })
            .collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}
