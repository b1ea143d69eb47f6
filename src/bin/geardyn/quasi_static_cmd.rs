//! `geardyn quasi-static`: the loaded static transmission error, mesh stiffness and load per
//! pair along one mesh cycle for each torque (rigid supports). Presentation only: the
//! equilibria come from `geardyn::analysis`.

use geardyn::analysis::{QuasiStaticPoint, mesh_cycle, summarise};
use geardyn::contact::{HybridMesh, Side};
use geardyn::geometry::PairGeometry;
use geardyn::plot::{self, Axes, Figure, PALETTE, PlotError};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// Pinion torques, N·m, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "200")]
    pub torque: Vec<f64>,
    /// Configuration file (TOML); the FZG C pair when omitted.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Folder for the CSV files and plots.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Samples over the mesh cycle.
    #[arg(long, default_value_t = 120)]
    pub samples: usize,
    /// `--json`: one object whose `torques` holds a summary per torque.
    #[command(flatten)]
    pub output: crate::progress::Output,
}

/// A figure of labelled polylines on one panel.
pub struct LineFigure {
    pub axes: Axes,
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

impl Figure for LineFigure {
    fn size(&self) -> (u32, u32) {
        (1000, 650)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let mut chart = plot::panel(root, &self.axes)?;
        for (i, (label, points)) in self.series.iter().enumerate() {
            let style = PALETTE[i % PALETTE.len()].stroke_width(2);
            plot::polyline(&mut chart, points.iter().copied(), style, label)?;
        }
        plot::legend(&mut chart, SeriesLabelPosition::UpperRight)
    }
}

/// Range of the values with a 5 % margin (a unit range around a constant).
pub fn padded_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        low = low.min(v);
        high = high.max(v);
    }
    if !low.is_finite() {
        return 0.0..1.0;
    }
    let pad = if high > low { 0.05 * (high - low) } else { 0.5 * low.abs().max(1.0) };
    low - pad..high + pad
}

/// The configuration and the hybrid mesh the arguments name.
pub fn build_mesh(
    config_path: Option<&PathBuf>,
) -> Result<(geardyn::config::Config, PairGeometry, HybridMesh), String> {
    let config = crate::load_config(config_path.map(|p| p.as_path()))?;
    let folder = config_path.and_then(|p| p.parent()).unwrap_or(Path::new("."));
    let pair = PairGeometry::from_config(&config).map_err(|e| e.to_string())?;
    let mesh = HybridMesh::from_config(&config, folder)?;
    Ok((config, pair, mesh))
}

/// Uniform pinion roll lengths over one base pitch from the start of contact.
pub fn cycle_rolls(pair: &PairGeometry, samples: usize) -> Vec<f64> {
    let n = samples.max(2);
    (0..n).map(|i| pair.sharp_tip.start + pair.relations.base_pitch * i as f64 / n as f64).collect()
}

fn csv(points: &[QuasiStaticPoint]) -> String {
    let mut text = String::from(
        "pinion_roll_length_m,pinion_angle_rad,transmission_error_m,mesh_stiffness_n_per_m,secant_stiffness_n_per_m,normal_force_n,pairs_in_contact",
    );
    for k in 0..3 {
        let _ = write!(text, ",pair{k}_pinion_tooth,pair{k}_force_n,pair{k}_contact_x_m,pair{k}_contact_y_m");
    }
    text.push('\n');
    for p in points {
        let e = &p.evaluation;
        let _ = write!(
            text,
            "{:e},{:e},{:e},{:e},{:e},{:e},{}",
            p.roll_length,
            p.pinion_angle,
            p.transmission_error,
            p.mesh_stiffness,
            p.secant_stiffness,
            p.normal_force,
            e.pairs_in_contact
        );
        // The drive-side pairs, pinion tooth ascending (tooth 0 is the one the roll length follows).
        let mut drive: Vec<_> = e.pairs[..e.count].iter().filter(|c| c.side == Side::Drive).collect();
        drive.sort_by_key(|c| c.pinion_tooth);
        for k in 0..3 {
            match drive.get(k) {
                Some(c) => {
                    let _ = write!(text, ",{},{:e},{:e},{:e}", c.pinion_tooth, c.force, c.point.x, c.point.y);
                }
                None => text.push_str(",,,,"),
            }
        }
        text.push('\n');
    }
    text
}

pub fn run(args: &Args) -> Result<(), String> {
    if args.torque.is_empty() || args.torque.iter().any(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(format!("--torque needs positive values, got {:?}", args.torque));
    }
    let spinner = args.output.spinner("FE compliance of both gears");
    let built = build_mesh(args.config.as_ref());
    spinner.finish_and_clear();
    let (_, pair, mesh) = built?;
    let progress = args.output.bar(args.torque.len() as u64, "torques");
    let folder = crate::output_folder(&args.out)?;
    let rolls = cycle_rolls(&pair, args.samples);
    let mut summaries = Vec::new();
    let mut te_series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut stiffness_series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for &torque in &args.torque {
        let points = mesh_cycle(&mesh, torque, &rolls).map_err(|e| e.to_string())?;
        let summary = summarise(&points);
        let path = folder.join(format!("quasi_static_{torque}Nm.csv"));
        std::fs::write(&path, csv(&points)).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        let label = format!("{torque} N·m");
        te_series.push((
            label.clone(),
            points.iter().map(|p| (p.roll_length * 1e3, p.transmission_error * 1e6)).collect(),
        ));
        stiffness_series
            .push((label, points.iter().map(|p| (p.roll_length * 1e3, p.mesh_stiffness * 1e-6)).collect()));
        summaries.push(serde_json::json!({
            "torque_n_m": torque,
            "te_peak_to_peak_m": summary.te_peak_to_peak,
            "mean_transmission_error_m": summary.mean_transmission_error,
            "mean_mesh_stiffness_n_per_m": summary.mean_mesh_stiffness,
            "csv": path.display().to_string(),
        }));
        progress.inc(1);
    }
    progress.finish_and_clear();
    let mut plots = Vec::new();
    let x = padded_range(rolls.iter().map(|r| r * 1e3));
    for (stem, title, y_label, series) in [
        ("quasi_static_te", "Loaded static transmission error", "TE (µm)", te_series),
        ("quasi_static_stiffness", "Tangent mesh stiffness", "mesh stiffness (N/µm)", stiffness_series),
    ] {
        let y = padded_range(series.iter().flat_map(|(_, p)| p.iter().map(|q| q.1)));
        let figure = LineFigure {
            axes: Axes {
                title: title.into(),
                x_label: "pinion roll length of tooth 0 (mm)".into(),
                y_label: y_label.into(),
                x: x.clone(),
                y,
                equal_aspect: false,
            },
            series,
        };
        plots.extend(plot::save(&figure, &folder, stem).map_err(|e| e.to_string())?);
    }
    let plots: Vec<PathBuf> = plots;
    args.output
        .json(&serde_json::json!({ "torques": summaries, "plots": crate::progress::paths(&plots) }))?;
    if args.output.prose() {
        for s in &summaries {
            println!(
                "{} N·m: TE_pp {:.4} µm, mean mesh stiffness {:.2} N/µm",
                s["torque_n_m"],
                s["te_peak_to_peak_m"].as_f64().unwrap_or(f64::NAN) * 1e6,
                s["mean_mesh_stiffness_n_per_m"].as_f64().unwrap_or(f64::NAN) * 1e-6
            );
        }
    }
    Ok(())
}
