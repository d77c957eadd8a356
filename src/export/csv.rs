//! A table as CSV: a header line of the column names, one line per
//! row, text quoted where it needs to be, floats in Rust's shortest
//! round-trip form, dates as ISO `YYYY-MM-DD`, empty cells empty.

use super::{Table, TableSchema, Values};
use crate::error::{Error, Result};
use crate::files::AtomicFile;

fn csv_error(schema: &TableSchema, e: impl std::fmt::Display) -> Error {
    Error::Simulation(format!("writing `{}` as CSV: {e}", schema.name))
}

/// Writes `schema`'s header line.
fn write_header<W: std::io::Write>(w: &mut ::csv::Writer<W>, schema: &TableSchema) -> Result<()> {
    w.write_record(schema.columns.iter().map(|c| c.name))
        .map_err(|e| csv_error(schema, e))
}

/// Writes `table`'s rows, one line each.
fn write_rows<W: std::io::Write>(w: &mut ::csv::Writer<W>, table: &Table) -> Result<()> {
    for i in 0..table.len() {
        let row: Vec<String> = table
            .columns
            .iter()
            .map(|col| match col {
                Values::Text(v) => v[i].clone().unwrap_or_default(),
                Values::Int(v) => v[i].map_or(String::new(), |x| x.to_string()),
                Values::Float(v) => v[i].map_or(String::new(), |x| x.to_string()),
                Values::Date(v) => v[i].map_or(String::new(), |d| d.to_string()),
            })
            .collect();
        w.write_record(&row)
            .map_err(|e| csv_error(table.schema, e))?;
    }
    Ok(())
}

/// The bytes of `table` as CSV.
pub fn to_bytes(table: &Table) -> Result<Vec<u8>> {
    let mut w = ::csv::Writer::from_writer(Vec::new());
    write_header(&mut w, table.schema)?;
    write_rows(&mut w, table)?;
    w.into_inner().map_err(|e| csv_error(table.schema, e))
}

/// A CSV file of one schema being written chunk by chunk into an
/// [`AtomicFile`].
pub struct Writer {
    schema: &'static TableSchema,
    inner: ::csv::Writer<AtomicFile>,
}

impl Writer {
    /// Starts a file of `schema` with its header line.
    pub fn new(file: AtomicFile, schema: &'static TableSchema) -> Result<Self> {
        let mut inner = ::csv::Writer::from_writer(file);
        write_header(&mut inner, schema)?;
        Ok(Self { schema, inner })
    }

    /// Writes `table`'s rows (of this file's schema).
    pub fn write_rows(&mut self, table: &Table) -> Result<()> {
        write_rows(&mut self.inner, table)
    }

    /// Puts the file under its final name.
    pub fn finish(self) -> Result<()> {
        let schema = self.schema;
        self.inner
            .into_inner()
            .map_err(|e| csv_error(schema, e))?
            .commit()
    }
}
