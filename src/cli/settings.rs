//! The wear loop's numerical settings on the command line, shared by
//! `wear`, `forecast`, `compare` and `bench`: a preset and the flags that override it.

use clap::{Args, ValueEnum};
use railwear::fleet::wear_loop::{LoopParameters, ProfileUpdate, Settings, WearPatches};

/// A preset's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SettingsName {
    /// Trapezoidal steps of 0.1 mm, FASTSIM wear samples every 0.5 m
    /// staggered from step to step (docs/performance.md: how it stands
    /// against the reference).
    Fast,
    /// Euler steps of 0.1 mm, wear samples every 0.1 m, as every result up
    /// to issue 22 was validated.
    Reference,
}

/// A profile update's name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum UpdateName {
    /// Forward Euler: the step's rate on its start profile (reference).
    Euler,
    /// The trapezoidal rule, its end rate on a predicted profile (fast).
    Trapezoid,
}

/// The normal model of the wear samples' patches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PatchesName {
    /// Hertz's ellipse everywhere, stretched over the conformal band.
    Hertz,
    /// Kik & Piotrowski's non-Hertzian patch where it departs from Hertz's
    /// ellipse by more than 15 % (area, half-width or centre), Hertz's
    /// below 5 %, a sample split between them in between.
    Auto,
    /// The non-Hertzian patch everywhere.
    NonHertzian,
}

impl PatchesName {
    /// The wear loop's choice.
    pub fn patches(self) -> WearPatches {
        match self {
            PatchesName::Hertz => WearPatches::Hertz,
            PatchesName::Auto => WearPatches::Auto,
            PatchesName::NonHertzian => WearPatches::NonHertzian,
        }
    }
}

impl SettingsName {
    pub fn settings(self) -> Settings {
        match self {
            SettingsName::Fast => Settings::Fast,
            SettingsName::Reference => Settings::Reference,
        }
    }
}

/// Options of the wear loop's numerics.
#[derive(Debug, Args)]
pub struct LoopSettingsArgs {
    /// Numerical settings of the wear loop: `fast` or `reference`
    /// (docs/performance.md compares them); the four flags below override it.
    #[arg(long, value_enum, default_value = "reference")]
    settings: SettingsName,
    /// Most wear one step removes anywhere on a wheel, normal to the
    /// surface [mm] (both presets: 0.1).
    #[arg(long)]
    max_step_mm: Option<f64>,
    /// Distance between a pass's FASTSIM wear samples [m] (fast: 0.5, reference: 0.1).
    #[arg(long)]
    wear_interval_m: Option<f64>,
    /// How a step's wear rate makes the next profile (fast: trapezoid, the
    /// rate averaged with the rate on a predicted profile; reference: euler).
    #[arg(long, value_enum)]
    profile_update: Option<UpdateName>,
    /// Whether each step's wear samples start a golden-ratio fraction of
    /// their spacing further than the last step's (fast: true, reference: false).
    #[arg(long)]
    staggered_samples: Option<bool>,
    /// A wear sample takes the FASTSIM strips of its patch's last solved
    /// sample while its inputs stay within this share [-], e.g. 0.03; 0
    /// (the default) solves every sample.
    #[arg(long, default_value_t = 0.0)]
    fastsim_reuse: f64,
    /// Every wear rate, the wheels' and the rails', times this [-]: the
    /// wear law's coefficient scaled (1, the default: the law's own). At k
    /// the trajectory is the one at 1 with its distances divided by k.
    #[arg(long, default_value_t = 1.0)]
    wear_scale: f64,
    /// Where the wear samples' strips lie: on the non-Hertzian patch of
    /// the profiles where it departs from Hertz's ellipse (`auto`, the
    /// default), on Hertz's ellipse everywhere (`hertz`, as before issue
    /// 25) or on the patch wherever there is one (docs/models/wear.md);
    /// the dynamics keep Hertz's ellipse either way.
    #[arg(long, value_enum, default_value = "auto")]
    wear_patches: PatchesName,
}

impl LoopSettingsArgs {
    /// The preset.
    pub fn settings(&self) -> Settings {
        self.settings.settings()
    }

    /// `params` with the preset, the overrides and the reuse applied.
    pub fn apply(&self, params: LoopParameters) -> anyhow::Result<LoopParameters> {
        let mut p = self.settings().applied(params);
        // Their ranges are checked where the loops are built, the field named.
        if let Some(mm) = self.max_step_mm {
            p.max_step_depth = mm * 1e-3;
        }
        if let Some(m) = self.wear_interval_m {
            p.wear_interval = m;
        }
        if let Some(s) = self.staggered_samples {
            p.staggered_samples = s;
        }
        if let Some(u) = self.profile_update {
            p.update = match u {
                UpdateName::Euler => ProfileUpdate::Euler,
                UpdateName::Trapezoid => ProfileUpdate::Trapezoid,
            };
        }
        p.fastsim_reuse = fastsim_reuse(self.fastsim_reuse)?;
        p.wear_scale = self.wear_scale;
        p.patches = self.wear_patches.patches();
        Ok(p)
    }
}

/// The FASTSIM reuse tolerance of `--fastsim-reuse` (0: none).
pub fn fastsim_reuse(tolerance: f64) -> anyhow::Result<Option<f64>> {
    anyhow::ensure!(
        (0.0..=0.5).contains(&tolerance),
        "--fastsim-reuse must be between 0 and 0.5 (got {tolerance})"
    );
    Ok((tolerance > 0.0).then_some(tolerance))
}
