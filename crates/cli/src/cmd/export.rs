//! `steerfeel export fmu`: the controller as an FMI 2.0 Co-Simulation FMU (docs/fmu.md).

use crate::args::load_calibration;
use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use std::path::{Path, PathBuf};
use steerfeel_core::{Calibration, Style};
use steerfeel_io::write_atomic;
use steerfeel_sim::controller::personalized::core_vehicle_parameters;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

use crate::args::StyleArg;

const EXAMPLES: &str = "Examples:
  steerfeel export fmu --out steerfeel_controller.fmu
  steerfeel export fmu --out rav4.fmu --vehicle rav4-2017 --style aggressive
  steerfeel export fmu --out tuned.fmu --calibration cal.toml";

/// The environment variable that names the FMU's shared library, overriding the search beside the
/// `steerfeel` executable.
pub const LIBRARY_ENV: &str = "STEERFEEL_FMU_LIBRARY";
const LIBRARY_NAME: &str = "libsteerfeel_controller.so";

/// Export subcommands.
#[derive(Subcommand)]
pub enum ExportCommand {
    /// Write the controller as an FMI 2.0 Co-Simulation FMU (model identifier
    /// steerfeel_controller, linux64) with the calibration baked in.
    #[command(after_help = EXAMPLES)]
    Fmu(FmuArgs),
}

/// Arguments of `export fmu`.
#[derive(Args)]
pub struct FmuArgs {
    /// The .fmu file to write (whole or not at all).
    #[arg(long)]
    out: PathBuf,
    /// The start style (the FMU's `style` parameter can change it).
    #[arg(long, value_enum, default_value_t = StyleArg::Normal)]
    style: StyleArg,
    /// A vehicle preset (paper, paper-as-printed, rav4-2017) or TOML file whose default
    /// calibration is baked in.
    #[arg(long, default_value = "paper", conflicts_with = "calibration")]
    vehicle: String,
    /// A complete calibration TOML (as `steerfeel vehicle calibration` writes) to bake in instead.
    #[arg(long)]
    calibration: Option<PathBuf>,
}

/// Runs an export subcommand.
pub fn run(cmd: ExportCommand) -> Result<()> {
    match cmd {
        ExportCommand::Fmu(args) => fmu(&args),
    }
}

/// The FMU's shared library: `$STEERFEEL_FMU_LIBRARY`, else the newer of
/// `libsteerfeel_controller.so` beside this executable and in its `deps/` (cargo builds it in
/// `deps/` with every build and test, and copies it beside the executable only on `cargo build`,
/// so the copy beside it can be stale).
fn library_path() -> Result<PathBuf> {
    if let Some(p) = std::env::var_os(LIBRARY_ENV) {
        return Ok(PathBuf::from(p));
    }
    let exe = std::env::current_exe().context("cannot locate the steerfeel executable")?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    if let Some(newest) =
        newest_file(&[dir.join(LIBRARY_NAME), dir.join("deps").join(LIBRARY_NAME)])
    {
        return Ok(newest);
    }
    bail!(
        "cannot find {LIBRARY_NAME} beside {} (build it with `cargo build -p steerfeel-fmu`, or name it with {LIBRARY_ENV})",
        exe.display()
    )
}

/// The most recently modified of `candidates` that exist (the first of equals); `None` if none
/// does.
fn newest_file(candidates: &[PathBuf]) -> Option<PathBuf> {
    let mut best: Option<(std::time::SystemTime, &PathBuf)> = None;
    for c in candidates {
        let Ok(meta) = std::fs::metadata(c) else {
            continue;
        };
        if !meta.is_file() {
            continue;
        }
        let modified = meta.modified().unwrap_or(std::time::UNIX_EPOCH);
        if best.is_none_or(|(t, _)| modified > t) {
            best = Some((modified, c));
        }
    }
    best.map(|(_, p)| p.clone())
}

fn fmu(args: &FmuArgs) -> Result<()> {
    let style: Style = args.style.into();
    let (calibration, origin) = match &args.calibration {
        Some(path) => (load_calibration(path)?, path.display().to_string()),
        None => {
            let plant = PlantConfig {
                vehicle: VehicleParams::from_name_or_file(&args.vehicle)?,
                eps: EpsParams::default(),
                road: RoadSurface::DRY,
            };
            let cal = Calibration::for_vehicle(&core_vehicle_parameters(&plant));
            (cal, format!("default for vehicle `{}`", plant.vehicle.name))
        }
    };
    let library = library_path()?;
    let bytes =
        std::fs::read(&library).with_context(|| format!("cannot read {}", library.display()))?;
    let fmu = steerfeel_controller::export::build_fmu(&bytes, &calibration, style)
        .map_err(|e| anyhow::anyhow!("{origin}: {e}"))?;
    write_atomic(&args.out, &fmu)?;
    eprintln!(
        "wrote {} ({} bytes): style {}, calibration {origin}",
        args.out.display(),
        fmu.len(),
        style.name()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::newest_file;

    #[test]
    fn the_newest_library_wins_over_a_stale_copy() {
        let dir =
            std::env::temp_dir().join(format!("steerfeel-export-newest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (old, new, missing) = (dir.join("old.so"), dir.join("new.so"), dir.join("none.so"));
        std::fs::write(&old, b"old").unwrap();
        std::fs::write(&new, b"new").unwrap();
        let t = std::time::SystemTime::now();
        let set = |p: &std::path::Path, age_s: u64| {
            let f = std::fs::File::options().write(true).open(p).unwrap();
            f.set_modified(t - std::time::Duration::from_secs(age_s))
                .unwrap();
        };
        set(&old, 3600);
        set(&new, 10);
        assert_eq!(newest_file(&[old.clone(), new.clone()]), Some(new.clone()));
        assert_eq!(newest_file(&[new.clone(), old.clone()]), Some(new.clone()));
        assert_eq!(
            newest_file(&[missing.clone(), old.clone()]),
            Some(old.clone())
        );
        assert_eq!(newest_file(&[missing]), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
