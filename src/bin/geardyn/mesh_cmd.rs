//! `geardyn mesh`: draws each gear's FE mesh and its deformed shape under a unit load (PNG and
//! SVG), so that a person can check them by eye.

use crate::geometry_cmd::load_config;
use geardyn::fe::{mesh_png, mesh_svg, pair_compliance};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct MeshArgs {
    /// Configuration file (TOML); the FZG C pair when omitted.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Folder for the drawings.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Magnification of the displacements; 0 scales the largest to 3 % of the tip radius.
    #[arg(long, default_value_t = 0.0)]
    scale: f64,
    #[command(flatten)]
    output: crate::progress::Output,
}

pub fn run(args: &MeshArgs) -> Result<(), String> {
    let config = load_config(args.config.as_ref())?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let spinner = args.output.spinner("FE compliance of both gears");
    let gears = pair_compliance(&config).map_err(|e| e.to_string());
    spinner.finish_and_clear();
    let gears = gears?;
    let mut summaries = serde_json::Map::new();
    for (name, gear) in ["pinion", "wheel"].iter().zip(&gears) {
        let mesh = &gear.sector.mesh;
        let u = &gear.middle_load_displacement;
        let largest = u.chunks(2).map(|d| d[0].hypot(d[1])).fold(0.0, f64::max);
        let extent = mesh.nodes.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let scale = if args.scale > 0.0 { args.scale } else { 0.03 * extent / largest.max(1e-300) };
        let png = args.out.join(format!("mesh_{name}.png"));
        let svg = args.out.join(format!("mesh_{name}.svg"));
        mesh_png(&png, mesh, Some((u, scale)), 1600, None)?;
        // A close-up of the loaded tooth 0 and its neighbours' roots (tooth 0 is on +y).
        let tip = extent;
        let window = [[-0.35 * tip, 0.7 * tip], [0.35 * tip, 1.02 * tip]];
        let close_up = args.out.join(format!("mesh_{name}_tooth.png"));
        mesh_png(&close_up, mesh, Some((u, scale / 3.0)), 1600, Some(window))?;
        std::fs::write(&svg, mesh_svg(mesh, Some((u, scale)), true))
            .map_err(|e| format!("cannot write {}: {e}", svg.display()))?;
        let t = gear.times;
        summaries.insert(
            name.to_string(),
            serde_json::json!({
                "elements": mesh.elements.len(),
                "free_dofs": gear.dofs,
                "nodes": mesh.nodes.len(),
                "largest_unit_load_displacement_m_per_n": largest,
                "displacement_scale": scale,
                "fe_time_s": (t.mesh + t.assembly + t.symbolic + t.numeric + t.solves + t.tables).as_secs_f64(),
                "files": crate::progress::paths(&[png.clone(), svg.clone(), close_up.clone()]),
            }),
        );
        args.output.say(format_args!(
            "{name}: {} elements, {} free DOF; unit load at mid-flank, displacements ×{scale:.3e}; \
             mesh {:.1} ms, assembly {:.1} ms, factorisation {:.1} ms, solves {:.1} ms, tables {:.1} ms → {}",
            mesh.elements.len(),
            gear.dofs,
            t.mesh.as_secs_f64() * 1e3,
            t.assembly.as_secs_f64() * 1e3,
            (t.symbolic + t.numeric).as_secs_f64() * 1e3,
            t.solves.as_secs_f64() * 1e3,
            t.tables.as_secs_f64() * 1e3,
            png.display()
        ));
    }
    args.output.json(&serde_json::Value::Object(summaries))
}
