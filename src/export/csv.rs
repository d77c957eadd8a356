//! A [`Table`] as CSV: a header line of the column names, one line per
//! row, text quoted where it needs to be, floats in Rust's shortest
//! round-trip form, dates as ISO `YYYY-MM-DD`, empty cells empty.

use super::{Table, Values};
use crate::error::{Error, Result};

/// The bytes of `table` as CSV.
pub fn to_bytes(table: &Table) -> Result<Vec<u8>> {
    let err =
        |e: ::csv::Error| Error::Simulation(format!("writing `{}` as CSV: {e}", table.schema.name));
    let mut w = ::csv::Writer::from_writer(Vec::new());
    w.write_record(table.schema.columns.iter().map(|c| c.name))
        .map_err(err)?;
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
        w.write_record(&row).map_err(err)?;
    }
    w.into_inner()
        .map_err(|e| Error::Simulation(format!("writing `{}` as CSV: {e}", table.schema.name)))
}
