//! Progress bars and the `--json` / `--quiet` conventions shared by every command: progress goes
//! to stderr (hidden with `--quiet`, and by indicatif when stderr is no terminal), prose to stdout
//! unless `--quiet` or `--json`, and `--json` prints exactly one object on stdout.

use indicatif::{ProgressBar, ProgressStyle};

/// The output switches every command takes.
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct Output {
    /// Print one JSON summary object on stdout (SI units, named in the keys) and no prose.
    #[arg(long)]
    pub json: bool,
    /// No progress bars and no prose (errors still go to stderr; `--json` still prints).
    #[arg(long)]
    pub quiet: bool,
}

impl Output {
    /// Whether human-readable lines go to stdout.
    pub fn prose(&self) -> bool {
        !(self.json || self.quiet)
    }

    /// Prints a line of prose unless `--quiet` or `--json`.
    pub fn say(&self, line: impl std::fmt::Display) {
        if self.prose() {
            println!("{line}");
        }
    }

    /// A bar of `length` steps labelled `what`, hidden with `--quiet`.
    pub fn bar(&self, length: u64, what: &str) -> ProgressBar {
        if self.quiet {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(length);
        let template = format!("{what} {{bar:40}} {{pos}}/{{len}}, {{elapsed}} elapsed, {{eta}} left");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            bar.set_style(style);
        }
        bar
    }

    /// A spinner for a step of unknown length, hidden with `--quiet`.
    pub fn spinner(&self, what: &str) -> ProgressBar {
        if self.quiet {
            return ProgressBar::hidden();
        }
        let spinner = ProgressBar::new_spinner();
        spinner.set_message(what.to_string());
        spinner.enable_steady_tick(std::time::Duration::from_millis(120));
        spinner
    }

    /// Prints `summary` as one JSON object when `--json` is given.
    pub fn json(&self, summary: &serde_json::Value) -> Result<(), String> {
        if self.json {
            println!("{}", serde_json::to_string_pretty(summary).map_err(|e| e.to_string())?);
        }
        Ok(())
    }
}

/// Paths as JSON strings.
pub fn paths(paths: &[std::path::PathBuf]) -> serde_json::Value {
    paths.iter().map(|p| p.display().to_string()).collect()
}
