//! One hybrid mesh evaluation allocates nothing (the hot path of every right-hand side):
//! counted with a global allocator wrapper.

use geardyn::analysis::equilibrium;
use geardyn::config::Config;
use geardyn::contact::{HybridMesh, MeshEvaluation, MeshState};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_mesh_evaluation_does_not_allocate() {
    let config = Config::default();
    let mesh = HybridMesh::from_config(&config, std::path::Path::new(".")).unwrap();
    let [r_bp, r_bw] = mesh.base_radius;
    let mut evaluation = MeshEvaluation::default();
    let angle = -0.2;
    let point = equilibrium(&mesh, angle, 200.0, 20e-6, &mut evaluation).unwrap();
    let mut state = MeshState::default();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    // Over part of a mesh cycle at speed: pairs enter and leave, the solve changes sets.
    for step in 0..400 {
        let turn = angle + 1e-3 * f64::from(step);
        state.coordinates[2] = turn;
        state.coordinates[5] = (r_bp * turn - point.transmission_error) / r_bw;
        state.velocities[2] = 157.0;
        state.velocities[5] = 157.0 * r_bp / r_bw;
        mesh.evaluate(&state, &mut evaluation).unwrap();
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations during 400 evaluations");
}

/// The tabulated rung's evaluation (the lumped mesh with the table's force law) allocates
/// nothing either, on both sides and in the backlash.
#[test]
fn a_tabulated_mesh_evaluation_does_not_allocate() {
    use geardyn::contact::lumped::LumpedMesh;
    use geardyn::contact::tabulated::MeshTable;
    let config = Config::default();
    let pair = geardyn::geometry::PairGeometry::from_config(&config).unwrap();
    let mesh = HybridMesh::from_config(&config, std::path::Path::new(".")).unwrap();
    let table = MeshTable::from_config(&config, &mesh).unwrap();
    let lumped = LumpedMesh::tabulated(&config, &pair, 0.2, table).unwrap();
    let [r_bp, r_bw] = mesh.base_radius;
    let backlash = pair.relations.normal_backlash;
    let mut evaluation = MeshEvaluation::default();
    let mut state = MeshState::default();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for step in 0..1200 {
        let turn = -0.2 + 1e-3 * f64::from(step);
        // Drive contact, the backlash and coast contact in turn.
        let te = [30e-6, -0.5 * backlash, -backlash - 30e-6][step as usize % 3];
        state.coordinates[2] = turn;
        state.coordinates[5] = (r_bp * turn - te) / r_bw;
        state.velocities[2] = 157.0;
        state.velocities[5] = 157.0 * r_bp / r_bw;
        lumped.evaluate(&state, &mut evaluation);
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations during 1200 evaluations");
}
