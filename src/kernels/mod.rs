//! The GPU kernels, one folder each beside its `shaders/<name>.wgsl`: its
//! records (`#[repr(C)]` Pod structs mirrored field by field in WGSL, and
//! its batch), its CPU twin of the same name (`cpu.rs`, f64, the
//! reference) and its host side (`gpu.rs`, over the [`crate::gpu`]
//! context). [`KERNELS`] is the one registry of their WGSL that the GPU
//! backend compiles and the tests validate. The layer sits below
//! `backend` and above the physics and the GPU context; it never points
//! back up.

pub mod creep_forces;
pub mod distribute_wear;
pub mod fastsim_strips;
pub mod integrate_pass;
pub mod patch;

use creep_forces::records::{CREEP_LAWS_WGSL, CREEP_RECORDS_WGSL, CREEP_WGSL};
use distribute_wear::records::{DISTRIBUTE_WGSL, WEAR_RECORDS_WGSL};
use fastsim_strips::records::{FASTSIM_RECORDS_WGSL, FASTSIM_WGSL};
use integrate_pass::records::{PASS_RECORDS_WGSL, PASS_WGSL};
use patch::PATCH_WGSL;

/// One GPU kernel.
#[derive(Debug, Clone, Copy)]
pub struct Kernel {
    /// Its name: the WGSL entry point and the file `shaders/<name>.wgsl`.
    pub name: &'static str,
    /// Its WGSL in order: the shared records and functions it needs, then its own file.
    pub parts: &'static [&'static str],
}

impl Kernel {
    /// The whole source the kernel is compiled from.
    pub fn wgsl(&self) -> String {
        self.parts.join("\n")
    }
}

/// Every kernel, in the order the backend builds them.
pub const KERNELS: [Kernel; 4] = [
    Kernel {
        name: fastsim_strips::NAME,
        parts: &[PATCH_WGSL, FASTSIM_RECORDS_WGSL, FASTSIM_WGSL],
    },
    Kernel {
        name: creep_forces::NAME,
        parts: &[PATCH_WGSL, CREEP_RECORDS_WGSL, CREEP_LAWS_WGSL, CREEP_WGSL],
    },
    Kernel {
        name: integrate_pass::NAME,
        parts: &[
            PATCH_WGSL,
            CREEP_RECORDS_WGSL,
            CREEP_LAWS_WGSL,
            PASS_RECORDS_WGSL,
            PASS_WGSL,
        ],
    },
    Kernel {
        name: distribute_wear::NAME,
        parts: &[WEAR_RECORDS_WGSL, DISTRIBUTE_WGSL],
    },
];

/// The kernel named `name`.
pub fn kernel(name: &str) -> Option<&'static Kernel> {
    KERNELS.iter().find(|k| k.name == name)
}
