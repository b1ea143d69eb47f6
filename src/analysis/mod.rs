//! Analyses built on the transmission (MODEL.md §8): spectra, and the quasi-static
//! equilibrium of the mesh along a mesh cycle (rigid supports for now).

pub mod quasi_static;
pub mod spectrum;

pub use quasi_static::{
    CycleSummary, QuasiStaticError, QuasiStaticPoint, equilibrium, mesh_cycle, summarise,
};
