//! The built-in demo fleet: its fleet file, its wheelset list, its
//! measured profiles and its (synthetic) measurement history, embedded so
//! that it runs from any folder.

/// The fleet file.
pub const FLEET: &str = include_str!("../../../datasets/fleet/demo.toml");
/// The wheelset list.
pub const WHEELSETS: &str = include_str!("../../../datasets/fleet/wheelsets.csv");
/// The measurement history `railwear calibrate` fits without arguments
/// (scripts/make-demo-measurements.py: known factors, gauge noise).
pub const MEASUREMENTS: &str = include_str!("../../../datasets/fleet/measurements.csv");
/// The measured profiles the wheelset list names, by file name.
pub const PROFILES: [(&str, &str); 8] = [
    (
        "profiles/wagon-100k-left.csv",
        include_str!("../../../datasets/fleet/profiles/wagon-100k-left.csv"),
    ),
    (
        "profiles/wagon-100k-right.csv",
        include_str!("../../../datasets/fleet/profiles/wagon-100k-right.csv"),
    ),
    (
        "profiles/wagon-200k-left.csv",
        include_str!("../../../datasets/fleet/profiles/wagon-200k-left.csv"),
    ),
    (
        "profiles/wagon-200k-right.csv",
        include_str!("../../../datasets/fleet/profiles/wagon-200k-right.csv"),
    ),
    (
        "profiles/lrv-50k-left.csv",
        include_str!("../../../datasets/fleet/profiles/lrv-50k-left.csv"),
    ),
    (
        "profiles/lrv-50k-right.csv",
        include_str!("../../../datasets/fleet/profiles/lrv-50k-right.csv"),
    ),
    (
        "profiles/y25-6k-left.csv",
        include_str!("../../../datasets/fleet/profiles/y25-6k-left.csv"),
    ),
    (
        "profiles/y25-6k-right.csv",
        include_str!("../../../datasets/fleet/profiles/y25-6k-right.csv"),
    ),
];
