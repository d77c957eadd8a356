//! A table of inputs (the wheelset list, a measurement history) as rows
//! of cells, read from CSV with a header or from Parquet, and the checks
//! every cell gets: text, a number, a number in a range, a name among the
//! fleet's. An error names the file, the row (CSV line, or Parquet row)
//! and the column, and what was expected.

use super::input_error;
use crate::error::{Error, Result};
use crate::parquet_rows::{Field, ParquetFile};

/// One cell of a table.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Cell {
    Text(String),
    Number(f64),
    /// A Parquet date (or timestamp, its day in UTC).
    Date(chrono::NaiveDate),
    Null,
}

/// The day `days` after 1970-01-01 (Parquet's epoch).
fn day_after_epoch(days: i64) -> Option<chrono::NaiveDate> {
    chrono::NaiveDate::from_ymd_opt(1970, 1, 1)?
        .checked_add_signed(chrono::TimeDelta::try_days(days)?)
}

impl Cell {
    /// A Parquet field as a cell: text, a number or empty; `None` for
    /// another kind (a list, a date …).
    pub(super) fn of(field: &Field) -> Option<Self> {
        Some(match field {
            Field::Null => Cell::Null,
            Field::Str(s) => Cell::Text(s.clone()),
            Field::Bool(b) => Cell::Text(b.to_string()),
            Field::Byte(v) => Cell::Number(*v as f64),
            Field::Short(v) => Cell::Number(*v as f64),
            Field::Int(v) => Cell::Number(*v as f64),
            Field::Long(v) => Cell::Number(*v as f64),
            Field::UByte(v) => Cell::Number(*v as f64),
            Field::UShort(v) => Cell::Number(*v as f64),
            Field::UInt(v) => Cell::Number(*v as f64),
            Field::ULong(v) => Cell::Number(*v as f64),
            Field::Float(v) => Cell::Number(*v as f64),
            Field::Double(v) => Cell::Number(*v),
            Field::Date(days) => Cell::Date(day_after_epoch(i64::from(*days))?),
            Field::TimestampMillis(ms) => Cell::Date(day_after_epoch(ms.div_euclid(86_400_000))?),
            Field::TimestampMicros(us) => {
                Cell::Date(day_after_epoch(us.div_euclid(86_400_000_000))?)
            }
            _ => return None,
        })
    }
}

/// A table of inputs as rows of cells, from CSV or Parquet.
pub(super) struct RawTable {
    /// The file, as errors name it.
    pub(super) file: String,
    /// What a row number is in this file ("line" for CSV, "row" for Parquet).
    pub(super) row_word: &'static str,
    /// The columns' names.
    pub(super) columns: Vec<String>,
    /// (row number, cells in column order)
    pub(super) rows: Vec<(usize, Vec<Cell>)>,
}

impl RawTable {
    /// The table `name` (Parquet by its extension, else CSV) from `bytes`,
    /// named `shown` in errors.
    pub(super) fn read(bytes: Vec<u8>, name: &str, shown: &str) -> Result<Self> {
        if name.to_ascii_lowercase().ends_with(".parquet") {
            Self::from_parquet(bytes, shown)
        } else {
            Self::from_csv(&bytes, shown)
        }
    }

    fn from_csv(bytes: &[u8], file: &str) -> Result<Self> {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            input_error(
                file,
                0,
                "file",
                format!("not UTF-8 text ({e}); expected a CSV table or a .parquet file"),
            )
        })?;
        let t = crate::csv::Table::parse(text, file)?;
        let columns = t.columns().to_vec();
        let mut rows = Vec::new();
        for (line, fields) in t.rows() {
            if fields.len() != columns.len() {
                return Err(input_error(
                    file,
                    *line,
                    "row",
                    format!(
                        "{} fields; expected {}, one per column of the header",
                        fields.len(),
                        columns.len()
                    ),
                ));
            }
            rows.push((
                *line,
                fields
                    .iter()
                    .map(|f| {
                        if f.is_empty() {
                            Cell::Null
                        } else {
                            Cell::Text(f.to_string())
                        }
                    })
                    .collect(),
            ));
        }
        Ok(Self {
            file: file.to_string(),
            row_word: "line",
            columns,
            rows,
        })
    }

    fn from_parquet(bytes: Vec<u8>, file: &str) -> Result<Self> {
        let bad = |e: parquet::errors::ParquetError| {
            input_error(file, 0, "file", format!("not a readable Parquet file: {e}"))
        };
        let reader = ParquetFile::open(bytes).map_err(bad)?;
        let columns = reader.columns();
        let mut rows = Vec::new();
        for (i, row) in reader.rows().map_err(bad)?.enumerate() {
            let row = row.map_err(bad)?;
            let mut cells = vec![Cell::Null; columns.len()];
            for (name, field) in row.get_column_iter() {
                let Some(k) = columns.iter().position(|c| c == name) else {
                    continue;
                };
                cells[k] = Cell::of(field).ok_or_else(|| {
                    input_error(
                        file,
                        i + 1,
                        name,
                        format!(
                            "(row {}) a {field:?} value; expected text, a number or a date",
                            i + 1
                        ),
                    )
                })?;
            }
            rows.push((i + 1, cells));
        }
        Ok(Self {
            file: file.to_string(),
            row_word: "row",
            columns,
            rows,
        })
    }

    pub(super) fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    pub(super) fn required(&self, name: &str) -> Result<usize> {
        self.column(name).ok_or_else(|| {
            input_error(
                &self.file,
                0,
                name,
                format!("missing column; the list has [{}]", self.columns.join(", ")),
            )
        })
    }

    pub(super) fn error(&self, row: usize, column: &str, message: String) -> Error {
        input_error(
            &self.file,
            row,
            column,
            format!("({} {row}) {message}", self.row_word),
        )
    }

    pub(super) fn text<'c>(&self, row: &'c (usize, Vec<Cell>), k: usize) -> Result<&'c str> {
        match &row.1[k] {
            Cell::Text(s) if !s.trim().is_empty() => Ok(s.trim()),
            Cell::Number(_) => {
                Err(self.error(row.0, &self.columns[k], "a number; expected text".into()))
            }
            Cell::Date(d) => Err(self.error(
                row.0,
                &self.columns[k],
                format!("a date ({d}); expected text"),
            )),
            _ => Err(self.error(row.0, &self.columns[k], "empty; expected a value".into())),
        }
    }

    pub(super) fn number(&self, row: &(usize, Vec<Cell>), k: usize) -> Result<Option<f64>> {
        let name = &self.columns[k];
        let v = match &row.1[k] {
            Cell::Null => return Ok(None),
            Cell::Number(v) => *v,
            Cell::Date(d) => {
                return Err(self.error(row.0, name, format!("a date ({d}); expected a number")));
            }
            Cell::Text(s) => s
                .trim()
                .parse::<f64>()
                .map_err(|_| self.error(row.0, name, format!("`{s}` is not a number")))?,
        };
        if v.is_finite() {
            Ok(Some(v))
        } else {
            Err(self.error(row.0, name, format!("{v} is not a finite number")))
        }
    }

    /// The index of `name` among `names` (the fleet file's `what`s), or an
    /// error in `column` listing them.
    pub(super) fn lookup<'n>(
        &self,
        row: &(usize, Vec<Cell>),
        column: &str,
        what: &str,
        name: &str,
        names: impl Iterator<Item = &'n str> + Clone,
    ) -> Result<usize> {
        names.clone().position(|n| n == name).ok_or_else(|| {
            self.error(
                row.0,
                column,
                format!(
                    "unknown {what} `{name}`; the fleet file has [{}]",
                    names.collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    /// A required number in `[lo, hi]` (`unit` names the expected unit).
    pub(super) fn ranged(
        &self,
        row: &(usize, Vec<Cell>),
        k: usize,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64> {
        let name = &self.columns[k];
        let v = self
            .number(row, k)?
            .ok_or_else(|| self.error(row.0, name, "empty; expected a number".into()))?;
        if v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(self.error(row.0, name, format!("{v}; expected {lo} to {hi} {unit}")))
        }
    }
}
