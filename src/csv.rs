//! Minimal header-based CSV tables for batch inputs: a header line naming
//! the columns (any order, extra columns ignored), `#` comments and blank
//! lines skipped, comma separated. Errors name the file, line and column.

use crate::error::{Error, Result};

/// A parsed table: for each data line, its 1-based line number and fields.
pub struct Table<'a> {
    file: &'a str,
    columns: Vec<String>,
    rows: Vec<(usize, Vec<&'a str>)>,
}

impl<'a> Table<'a> {
    /// Parses `text`; `file` names it in errors.
    pub fn parse(text: &'a str, file: &'a str) -> Result<Self> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        });
        let (_, header) = lines.next().ok_or_else(|| Error::Input {
            file: file.into(),
            line: 0,
            field: "header".into(),
            message: "the file is empty; expected a header line naming the columns".into(),
        })?;
        let columns = header.split(',').map(|c| c.trim().to_string()).collect();
        let rows = lines
            .map(|(i, l)| (i + 1, l.split(',').map(str::trim).collect()))
            .collect();
        Ok(Self {
            file,
            columns,
            rows,
        })
    }

    /// Index of a required column.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| Error::Input {
                file: self.file.into(),
                line: 1,
                field: name.into(),
                message: format!(
                    "missing column; the header has [{}]",
                    self.columns.join(", ")
                ),
            })
    }

    /// The data rows: (line number, fields).
    pub fn rows(&self) -> &[(usize, Vec<&'a str>)] {
        &self.rows
    }

    /// The column names of the header.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// A finite number in column `idx` (named `name`) of a row.
    pub fn number(&self, row: &(usize, Vec<&str>), idx: usize, name: &str) -> Result<f64> {
        let err = |message: String| Error::Input {
            file: self.file.into(),
            line: row.0,
            field: name.into(),
            message,
        };
        let raw = row.1.get(idx).ok_or_else(|| {
            err(format!(
                "the line has {} fields, the header {}",
                row.1.len(),
                self.columns.len()
            ))
        })?;
        let v: f64 = raw
            .parse()
            .map_err(|_| err(format!("`{raw}` is not a number")))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(err(format!("`{raw}` is not a finite number")))
        }
    }
}
