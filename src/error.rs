//! Typed errors of the library. Every variant names what was wrong, where,
//! and what was expected, so the CLI can report it without a backtrace.

use std::path::PathBuf;

/// Errors the library reports instead of panicking or returning NaN.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A value in an input file is malformed or out of range.
    #[error("{file}:{line}: field `{field}`: {message}")]
    Input {
        /// The file (or `<stdin>`, `<built-in>`).
        file: String,
        /// 1-based line number (0 when the problem is with the file as a whole).
        line: usize,
        /// The column or quantity.
        field: String,
        /// What was found and what was expected.
        message: String,
    },
    /// A profile is unusable (too short, non-monotone, self-intersecting).
    #[error("profile {source_name}: {message}")]
    Profile {
        /// Where the profile came from.
        source_name: String,
        /// What is wrong with it.
        message: String,
    },
    /// A parameter is out of its physical range.
    #[error("parameter `{name}` = {value}: expected {expected}")]
    Parameter {
        /// The parameter's name, with its unit.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The range or condition it must satisfy.
        expected: &'static str,
    },
    /// The wheel and rail profiles do not meet for this wheelset position.
    #[error("no contact: {0}")]
    NoContact(String),
    /// An error of an earlier run, restored from its checkpoint (its words as it said them).
    #[error("{0}")]
    Restored(String),
    /// A time integration could not go on.
    #[error("simulation stopped: {0}")]
    Simulation(String),
    /// The GPU backend could not run: no adapter, or the device failed.
    #[error("GPU: {0}")]
    Gpu(String),
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that a parameter is finite and inside `[lo, hi]`.
pub fn check_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    expected: &'static str,
) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::Parameter {
            name,
            value,
            expected,
        })
    }
}

/// Reads a text file, naming it in the error.
pub fn read_text(path: &std::path::Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A TOML parse error of `file` as an input error, with the line it points at.
pub fn toml_error(text: &str, file: &str, e: &toml::de::Error) -> Error {
    let start = e.span().map(|s| s.start.min(text.len()));
    // The key of the line the error points at (`key = value`), or its table (`[table]`).
    let field = start
        .and_then(|at| {
            let begin = text[..at].rfind('\n').map_or(0, |i| i + 1);
            let line = text[begin..].lines().next()?.trim();
            let key = match line.split_once('=') {
                Some((k, _)) => k.trim(),
                None => line.trim_matches(|c| c == '[' || c == ']'),
            };
            (!key.is_empty()
                && key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.\"".contains(c)))
            .then(|| key.to_string())
        })
        .unwrap_or_else(|| "toml".into());
    Error::Input {
        file: file.to_string(),
        line: start.map_or(0, |at| text[..at].lines().count().max(1)),
        field,
        message: e.message().to_string(),
    }
}
