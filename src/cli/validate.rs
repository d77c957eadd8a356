//! `railwear validate`: every validation case, one row per quantity, as a
//! Markdown page on standard output (`docs/validation.md` is its output)
//! and as Parquet (or CSV).

use anyhow::Context;
use clap::Args;
use railwear::export::{Format, RunMetadata, write_table};
use railwear::validate::{CASES, Row, case, page, table};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Only these cases (comma separated; default: all light ones, and the heavy ones with --heavy).
    #[arg(long, value_delimiter = ',')]
    case: Vec<String>,
    /// Also run the heavy cases (minutes each: time-domain critical speeds, curving passes).
    #[arg(long)]
    heavy: bool,
    /// Folder for `validation.parquet` (or .csv); none written if absent.
    #[arg(long)]
    output_dir: Option<PathBuf>,
    /// File format of the table.
    #[arg(long, value_enum, default_value = "parquet")]
    format: Format,
    /// Folder of the reference data that standards' benchmarks need
    /// (EN 15302 Annex E, Hertz's exact table); the cases that need it are skipped without it.
    #[arg(long)]
    reference_dir: Option<PathBuf>,
    /// List the cases and stop.
    #[arg(long)]
    list: bool,
}

pub fn run(args: ValidateArgs) -> anyhow::Result<()> {
    if args.list {
        for c in CASES {
            println!("{}{}", c.name, if c.heavy { " (heavy)" } else { "" });
        }
        return Ok(());
    }
    let chosen: Vec<_> = if args.case.is_empty() {
        CASES.iter().filter(|c| args.heavy || !c.heavy).collect()
    } else {
        args.case
            .iter()
            .map(|n| {
                case(n).with_context(|| {
                    format!(
                        "unknown case `{n}`; cases: {}",
                        CASES.iter().map(|c| c.name).collect::<Vec<_>>().join(", ")
                    )
                })
            })
            .collect::<anyhow::Result<_>>()?
    };
    if let Some(dir) = &args.reference_dir {
        anyhow::ensure!(
            dir.is_dir(),
            "--reference-dir {}: no such folder",
            dir.display()
        );
    }
    let ctx = railwear::validate::Context {
        reference_dir: args.reference_dir.clone(),
    };
    let mut rows: Vec<Row> = Vec::new();
    for c in chosen {
        if c.needs_reference && ctx.reference_dir.is_none() {
            eprintln!("validate: {} skipped: it needs --reference-dir", c.name);
            continue;
        }
        eprintln!("validate: {}", c.name);
        rows.extend((c.run)(&ctx).with_context(|| format!("case {}", c.name))?);
    }
    print!("{}", page(&rows));
    let misses = rows.iter().filter(|r| !r.pass()).count();
    eprintln!(
        "validate: {} rows, {} pass, {misses} miss",
        rows.len(),
        rows.len() - misses
    );
    if let Some(dir) = &args.output_dir {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let command = std::env::args().collect::<Vec<_>>().join(" ");
        let meta = RunMetadata::new("cpu", &command, &[]);
        for f in write_table(&table(&rows), dir, args.format, &meta)? {
            eprintln!("validate: wrote {}", f.display());
        }
    }
    Ok(())
}
