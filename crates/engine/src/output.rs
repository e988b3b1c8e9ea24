//! Output files: atomic writes, and the typed rows of the cases' CSV tables.
//!
//! A curve row is a struct declared with [`csv_row!`](crate::csv_row): its field names are the CSV header, in
//! order, and each field's type says how it is written ([`Cell`]): counts (`u64`, `usize`) as
//! plain integers, measures (`f64`) with ten significant digits (`{:.9e}`). The same
//! declaration gives the row as floats for a checkpoint ([`CsvRow::to_floats`]) and back.

use std::fmt::Write as _;
use std::path::Path;

/// Write a file atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&tmp, data)?;
    std::fs::rename(&tmp, path)
}

/// One value of a CSV row: how it is written, read back, and held as a float in a checkpoint.
pub trait Cell: Copy {
    /// Append the value's text.
    fn write(self, out: &mut String);
    /// Read the value's text.
    fn parse(text: &str) -> Option<Self>;
    /// The value as a float (exact for counts below 2⁵³).
    fn to_f64(self) -> f64;
    /// The value from [`Cell::to_f64`]'s float.
    fn from_f64(v: f64) -> Self;
}

impl Cell for f64 {
    fn write(self, out: &mut String) {
        let _ = write!(out, "{self:.9e}");
    }
    fn parse(text: &str) -> Option<Self> {
        text.trim().parse().ok()
    }
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(v: f64) -> Self {
        v
    }
}

/// Counts: a plain integer in the CSV.
macro_rules! count_cell {
    ($($t:ty),*) => {$(
        impl Cell for $t {
            fn write(self, out: &mut String) {
                let _ = write!(out, "{self}");
            }
            fn parse(text: &str) -> Option<Self> {
                text.trim().parse().ok()
            }
            fn to_f64(self) -> f64 {
                self as f64
            }
            fn from_f64(v: f64) -> Self {
                v as $t
            }
        }
    )*};
}
count_cell!(u64, usize);

/// A row of a CSV table, declared with [`csv_row!`](crate::csv_row).
pub trait CsvRow: Sized {
    /// The column names, in order: the header.
    const COLUMNS: &'static [&'static str];
    /// Append the row's values, comma-separated (no line end).
    fn write(&self, out: &mut String);
    /// The row from its values' texts, in column order (`None` if one does not read or the
    /// count is wrong).
    fn parse(cells: &[&str]) -> Option<Self>;
    /// The values as floats, in column order.
    fn to_floats(&self) -> Vec<f64>;
    /// The row from [`CsvRow::to_floats`]' values (`None` if the count is wrong).
    fn from_floats(v: &[f64]) -> Option<Self>;
}

/// Declare a struct of named values and its [`CsvRow`]: the fields, in order, are the columns,
/// each named as its field and written as its type says ([`Cell`]).
#[macro_export]
macro_rules! csv_row {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty, )*
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
        }

        impl $crate::output::CsvRow for $name {
            const COLUMNS: &'static [&'static str] = &[$(stringify!($field)),*];

            fn write(&self, out: &mut String) {
                let mut first = true;
                $(
                    if !first {
                        out.push(',');
                    }
                    first = false;
                    $crate::output::Cell::write(self.$field, out);
                )*
                let _ = first;
            }

            fn parse(cells: &[&str]) -> Option<Self> {
                if cells.len() != Self::COLUMNS.len() {
                    return None;
                }
                let mut cells = cells.iter();
                Some($name {
                    $( $field: <$ty as $crate::output::Cell>::parse(cells.next()?)?, )*
                })
            }

            fn to_floats(&self) -> Vec<f64> {
                vec![$( $crate::output::Cell::to_f64(self.$field) ),*]
            }

            fn from_floats(v: &[f64]) -> Option<Self> {
                if v.len() != Self::COLUMNS.len() {
                    return None;
                }
                let mut v = v.iter();
                Some($name {
                    $( $field: <$ty as $crate::output::Cell>::from_f64(*v.next()?), )*
                })
            }
        }
    };
}

/// A CSV table: the header of `R`'s columns, then one line per row.
pub fn csv<R: CsvRow>(rows: &[R]) -> String {
    let mut s = R::COLUMNS.join(",");
    s.push('\n');
    for r in rows {
        r.write(&mut s);
        s.push('\n');
    }
    s
}

/// The rows of a table that [`csv`] wrote (`None` if its header is not `R`'s or a line does
/// not read).
pub fn parse_csv<R: CsvRow>(text: &str) -> Option<Vec<R>> {
    let mut lines = text.lines();
    if lines.next()? != R::COLUMNS.join(",") {
        return None;
    }
    lines
        .map(|line| R::parse(&line.split(',').collect::<Vec<_>>()))
        .collect()
}
