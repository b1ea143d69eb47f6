//! Quasi-static analysis (MODEL.md §8). The mesh-only equilibrium with rigid supports lives in
//! the contact layer ([`crate::contact::static_equilibrium`]), which the tabulated mesh needs
//! and which must not depend on the analyses (ARCHITECTURE.md: data flows one way); it is
//! re-exported here under its stable names. Flexible supports will extend this file.

pub use crate::contact::static_equilibrium::{
    CycleSummary, QuasiStaticError, QuasiStaticPoint, equilibrium, mesh_cycle, summarise,
};
