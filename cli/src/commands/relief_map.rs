//! `facegear relief-map`: the peak-to-peak loaded TE on a grid of pinion tip-relief amount ×
//! start diameter (× crowning), per torque, from the FE compliance computed once
//! (`fem::relief_map`); `relief_map.csv` written as the points come, one contour plot per torque
//! (and crowning) with its minimum marked, and `--write-config` with the chosen relief.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{anyhow, bail, Context, Result};
use clap::{Args, ValueEnum};
use fem::cycle::CycleSettings;
use fem::lte_extrema::ExtremaSettings;
use fem::relief_map::{
    grid_values, relief_map, relief_map_csv_header, relief_map_csv_row, ReliefCase, ReliefGrid,
    ReliefMap, ReliefPoint,
};
use geometry::{Design, ReliefShape};

use crate::commands::stiffness_torques::torque_tag;
use crate::plot_relief_map::{save_contour, ContourMap};

/// The relief's shape along the profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShapeArg {
    /// Linear in the roll angle (ISO 21771's linear profile modification).
    Linear,
    /// Parabolic in the roll angle.
    Parabolic,
}

/// Arguments of `facegear relief-map`.
#[derive(Debug, Clone, Args)]
#[command(
    after_help = "Example (from the repository root): a 10 × 10 map of the seed drive at its rated torque\n  facegear relief-map --config examples/seed-helicopter.toml --amount-m 0:30e-6:10 --start-diameter-m 60.5e-3:64e-3:10 --torque-n-m 400 --positions 32 --out out/relief --write-config out/relief/seed-relieved-400.toml"
)]
pub struct ReliefMapArgs {
    /// Design configuration (TOML); its `[modification.pinion]` is the base every cell starts
    /// from (the cell replaces its tip relief, and its crowning where `--crowning-m` is given).
    #[arg(long)]
    pub config: PathBuf,
    /// Tip-relief amounts C_a in m as FROM:TO:COUNT (COUNT ≥ 2 equally spaced values, both ends
    /// included; 0 is the unrelieved flank), e.g. `0:30e-6:10`.
    #[arg(long)]
    pub amount_m: String,
    /// Tip-relief start diameters in m as FROM:TO:COUNT (COUNT ≥ 2, strictly between the pinion's
    /// form and tip diameters), e.g. `60.5e-3:64e-3:10`. The start is a diameter, as
    /// `[modification.pinion] tip_relief_start_diameter_m` takes it.
    #[arg(long)]
    pub start_diameter_m: String,
    /// Lead crowning C_β in m: one value, or FROM:TO:COUNT (a third axis). Default: the
    /// design's crowning.
    #[arg(long)]
    pub crowning_m: Option<String>,
    /// The relief's shape.
    #[arg(long, value_enum, default_value = "linear")]
    pub shape: ShapeArg,
    /// Pinion torque(s) in N·m, comma separated, increasing (default: `[operating]
    /// pinion_torque_n_m`).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::list_flag::number)]
    pub torque_n_m: Vec<f64>,
    /// Positions over one mesh cycle (> 6; default: the config's `[fem] positions`).
    #[arg(allow_hyphen_values = true, long)]
    pub positions: Option<usize>,
    /// Output folder: `relief_map.csv` and `relief_map_<T>Nm.png/.svg` per torque
    /// (`…_crowning<k>` per crowning of a crowning axis).
    #[arg(long)]
    pub out: PathBuf,
    /// Write a copy of the config with the map's minimum at `--choose-torque-n-m` as its
    /// `[modification.pinion]` tip relief (and crowning), everything else kept.
    #[arg(long)]
    pub write_config: Option<PathBuf>,
    /// The torque whose minimum `--write-config` writes (one of `--torque-n-m`; default the
    /// config's rated `[operating] pinion_torque_n_m`).
    #[arg(long)]
    pub choose_torque_n_m: Option<f64>,
    /// The map's value is each cell's peak-to-peak loaded TE with its extremes refined between
    /// the positions until the bound on its error is at most this (m; `fem::lte_extrema`).
    #[arg(long, default_value_t = 20e-9, allow_hyphen_values = true)]
    pub pp_tolerance_m: f64,
    /// The most halvings of the position step in that refinement (0: the sampled peak-to-peak
    /// over the positions alone).
    #[arg(long, default_value_t = 10)]
    pub pp_max_levels: usize,
}

/// `FROM:TO:COUNT` (or one value, when `single` is allowed) as the grid's values.
///
/// # Errors
/// Not three numbers, a count that is not a positive integer, FROM ≥ TO with COUNT ≥ 2.
pub fn parse_axis(flag: &str, text: &str, single: bool) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let num = |s: &str| -> Result<f64> {
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| anyhow!("{flag} {text}: `{s}` is not a finite number"))
    };
    match parts.as_slice() {
        [one] if single => Ok(vec![num(one)?]),
        [from, to, count] => {
            let (a, b) = (num(from)?, num(to)?);
            let n: usize = count.parse().map_err(|_| {
                anyhow!("{flag} {text}: the count `{count}` is not a positive integer")
            })?;
            if n < 2 {
                bail!("{flag} {text}: give at least 2 values (FROM:TO:COUNT with COUNT ≥ 2)");
            }
            if a >= b {
                bail!("{flag} {text}: FROM must be below TO");
            }
            Ok(grid_values(a, b, n))
        }
        _ => bail!(
            "{flag} {text}: expected FROM:TO:COUNT{}, e.g. 0:30e-6:10",
            if single { " or one value" } else { "" }
        ),
    }
}

/// The flag that names a grid axis of the library's error.
fn flag_of(axis: &str) -> &'static str {
    match axis {
        "amount_m" => "--amount-m",
        "start_diameter_m" => "--start-diameter-m",
        "crowning_m" => "--crowning-m",
        _ => "--torque-n-m",
    }
}

/// Runs `facegear relief-map`.
///
/// # Errors
/// A bad flag or grid, an invalid config, FE or contact failures, unwritable outputs.
pub fn run(args: ReliefMapArgs) -> Result<()> {
    let cfg = crate::config::ConfigFile::read(&args.config)?;
    let cfg_name = cfg.file();
    let design = cfg.design().clone();
    let rated = cfg.pinion_torque_n_m()?;
    let positions = args.positions.unwrap_or(cfg.fem.positions);
    let harmonics = fem::loaded_te::HARMONICS;
    if positions <= 2 * harmonics {
        bail!("--positions {positions}: the loaded TE's first {harmonics} mesh harmonics need more than {} positions per mesh cycle (e.g. 16)", 2 * harmonics);
    }
    let torques = if args.torque_n_m.is_empty() {
        vec![rated]
    } else {
        args.torque_n_m.clone()
    };
    let grid = ReliefGrid {
        amounts_m: parse_axis("--amount-m", &args.amount_m, false)?,
        start_diameters_m: parse_axis("--start-diameter-m", &args.start_diameter_m, false)?,
        crownings_m: args
            .crowning_m
            .as_deref()
            .map(|c| parse_axis("--crowning-m", c, true))
            .transpose()?,
        shape: match args.shape {
            ShapeArg::Linear => ReliefShape::Linear,
            ShapeArg::Parabolic => ReliefShape::Parabolic,
        },
        torques_n_m: torques.clone(),
        peak_to_peak: ExtremaSettings {
            tolerance_m: args.pp_tolerance_m,
            max_levels: args.pp_max_levels,
        },
    };
    grid.peak_to_peak
        .check()
        .context("--pp-tolerance-m / --pp-max-levels")?;
    let (pinion, base) = match &design {
        Design::Spur(p) => (&p.pinion, p.pinion_modification),
        Design::FaceGear(d) => (&d.pinion, d.pinion_modification),
    };
    if let Err(e) = grid.check(pinion, &base) {
        let flag = match &e {
            fem::error::FemError::InvalidGrid { axis, .. } => flag_of(axis),
            _ => "the grid",
        };
        return Err(anyhow::Error::new(e).context(format!("{flag} ({cfg_name})")));
    }
    let choose = args.choose_torque_n_m.unwrap_or(rated);
    let chosen_index = torques.iter().position(|&t| t == choose);
    if args.write_config.is_some() && chosen_index.is_none() {
        bail!("--write-config writes the minimum at {choose} N·m (--choose-torque-n-m, default the rated [operating] pinion_torque_n_m), which is not among --torque-n-m {torques:?}: add it, or choose one of them");
    }
    if let Design::FaceGear(drive) = &design {
        let f = drive.misalignment.float_offset_m;
        crate::design_check::check_float(
            drive,
            f,
            &format!("{cfg_name}: [misalignment] float_offset_m = {f:e} m"),
        )?;
        let mesh = cfg.fem.mesh;
        crate::design_check::check_fe_teeth(
            drive,
            mesh.fine_teeth,
            (mesh.face_gear_model == fem::mesh::settings::BodyModel::Sector)
                .then_some(mesh.face_sector_teeth),
            &[f],
            &cfg_name,
        )?;
    }
    let folder = crate::io::out_folder(&args.out, "relief_map.csv and its plots")?;
    crate::out_dir::remove_stale_temporaries(&folder);
    let mesh = cfg.fem.mesh;
    let t0 = std::time::Instant::now();
    let stage = crate::progress::stage("FE bodies");
    // The bodies of both designs are the nominal ones: a modification changes the gaps only.
    let (spur_bodies, face_bodies) = match &design {
        Design::Spur(p) => (
            Some(
                fem::fe_bodies::spur_fe_bodies(p, &mesh, [1, 1])
                    .with_context(|| format!("FE compliance of {cfg_name}"))?,
            ),
            None,
        ),
        Design::FaceGear(d) => (
            None,
            Some(
                fem::fe_bodies::face_gear_fe_bodies(d, &mesh, 1)
                    .with_context(|| format!("FE compliance of {cfg_name}"))?,
            ),
        ),
    };
    stage.finish_and_clear();
    let compliance_s = t0.elapsed().as_secs_f64();
    eprintln!("FE compliance of both bodies computed once in {compliance_s:.1} s");
    let case = match (&design, &spur_bodies, &face_bodies) {
        (Design::Spur(pair), Some(b), _) => ReliefCase::Spur {
            pair,
            pinion: &b.pinion_flank,
            gear: &b.gear_flank,
            settings: CycleSettings {
                positions,
                ..CycleSettings::spur_defaults()
            },
        },
        (Design::FaceGear(drive), _, Some(b)) => ReliefCase::FaceGear {
            drive,
            pinion: &b.pinion_flank,
            face: &b.face_flank,
            settings: CycleSettings {
                positions,
                ..CycleSettings::face_gear_defaults()
            },
        },
        _ => bail!("the FE bodies computed do not match the design of {cfg_name}"),
    };
    let csv = folder.join("relief_map.csv");
    let header = relief_map_csv_header(&cfg_name);
    let file =
        std::fs::File::create(&csv).with_context(|| format!("creating {}", csv.display()))?;
    let writer = Mutex::new((std::io::BufWriter::new(file), None::<std::io::Error>));
    {
        let mut w = writer
            .lock()
            .map_err(|_| anyhow!("relief-map writer poisoned"))?;
        w.0.write_all(header.as_bytes())
            .with_context(|| format!("writing {}", csv.display()))?;
    }
    let n = grid.cells() * torques.len();
    let bar = crate::progress::bar(n as u64, "map points");
    let t1 = std::time::Instant::now();
    let on_point = |p: &ReliefPoint| {
        if let Ok(mut w) = writer.lock() {
            let line = relief_map_csv_row(p);
            if let Err(e) = w.0.write_all(line.as_bytes()).and_then(|_| w.0.flush()) {
                w.1.get_or_insert(e);
            }
        }
        bar.inc(1);
    };
    let map =
        relief_map(&case, &grid, &on_point).with_context(|| format!("relief map of {cfg_name}"))?;
    bar.finish_and_clear();
    let map_s = t1.elapsed().as_secs_f64();
    let (_, failed) = writer
        .into_inner()
        .map_err(|_| anyhow!("relief-map writer poisoned"))?;
    if let Some(e) = failed {
        return Err(anyhow::Error::new(e).context(format!("writing {}", csv.display())));
    }
    // The finished map replaces the file written as the points came, in the grid's order.
    let mut text = header;
    for p in &map.points {
        text.push_str(&relief_map_csv_row(p));
    }
    crate::io::write_atomic(&csv, text.as_bytes())?;
    println!(
        "{} points ({} cells × {} torques, {positions} positions each) in {map_s:.1} s ({:.2} s per cycle; compliance {compliance_s:.1} s, computed once) → {}",
        n,
        grid.cells(),
        torques.len(),
        map_s / n as f64,
        csv.display()
    );
    for t in 0..torques.len() {
        report_minimum(&map, t, &cfg_name)?;
        plot_torque(&map, t, &folder, &cfg_name)?;
    }
    if let (Some(path), Some(t)) = (&args.write_config, chosen_index) {
        let best = map
            .minimum(t)
            .ok_or_else(|| anyhow!("the map has no point at {choose} N·m"))?;
        let text = with_tip_relief(
            cfg.text(),
            &cfg_name,
            best,
            grid.shape,
            grid.crownings_m.is_some(),
        )?;
        // The copy must read back as the flank the map solved.
        let back = crate::config::ConfigFile::from_text(&text, path)
            .with_context(|| format!("the copy with the chosen relief ({})", path.display()))?;
        let written = match back.design() {
            Design::Spur(p) => p.pinion_modification,
            Design::FaceGear(d) => d.pinion_modification,
        };
        let solved = fem::relief_map::cell_modification(
            pinion,
            &base,
            grid.shape,
            best.amount_m,
            best.start_diameter_m,
            best.crowning_m,
        )?;
        if written != solved {
            bail!("the copy's [modification.pinion] reads back as {written:?}, not the map's cell {solved:?}");
        }
        if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            crate::io::ensure_dir(dir)?;
        }
        crate::io::write_atomic(path, text.as_bytes())?;
        println!(
            "--write-config: the minimum at {choose} N·m written into {}",
            path.display()
        );
    }
    Ok(())
}

/// Prints the minimum at torque index `t` and whether it lies inside the grid.
fn report_minimum(map: &ReliefMap, t: usize, cfg_name: &str) -> Result<()> {
    let best = map
        .minimum(t)
        .ok_or_else(|| anyhow!("no point at torque {t}"))?;
    let g = &map.grid;
    let [a, s, _] = best.cell;
    let edge = a == 0 || a + 1 == g.amounts_m.len() || s == 0 || s + 1 == g.start_diameters_m.len();
    let none = map
        .at(t, [0, s, best.cell[2]])
        .filter(|p| p.amount_m == 0.0);
    let unconverged = map
        .points
        .iter()
        .filter(|p| p.torque_index == t && !p.peak_to_peak.converged)
        .count();
    println!(
        "{cfg_name} at {} N·m: least p-p loaded TE {:.4} µm (bound {:.1} nm{}) with a tip relief of {:.2} µm from d = {:.3} mm (roll {:.4} rad), crowning {:.2} µm{}{}; {unconverged} cells unconverged (bound above --pp-tolerance-m {:.1} nm)",
        g.torques_n_m[t],
        best.value_m() * 1e6,
        best.peak_to_peak.error_bound_m * 1e9,
        if best.peak_to_peak.converged { "" } else { ", unconverged" },
        best.amount_m * 1e6,
        best.start_diameter_m * 1e3,
        best.start_roll_rad,
        best.crowning_m * 1e6,
        none.map_or(String::new(), |p| format!("; unrelieved {:.4} µm", p.value_m() * 1e6)),
        if edge { " (on the grid's edge: widen the grid)" } else { " (inside the grid)" },
        g.peak_to_peak.tolerance_m * 1e9
    );
    Ok(())
}

/// One contour plot per crowning at torque index `t`, the minimum marked.
fn plot_torque(map: &ReliefMap, t: usize, folder: &Path, cfg_name: &str) -> Result<()> {
    let g = &map.grid;
    let xs: Vec<f64> = g.amounts_m.iter().map(|a| a * 1e6).collect();
    let ys: Vec<f64> = g.start_diameters_m.iter().map(|d| d * 1e3).collect();
    let torque = g.torques_n_m[t];
    for (c, crowning) in map.crownings_m.iter().enumerate() {
        let z: Vec<Vec<f64>> = (0..ys.len())
            .map(|s| {
                (0..xs.len())
                    .map(|a| map.at(t, [a, s, c]).map_or(f64::NAN, |p| p.value_m() * 1e6))
                    .collect()
            })
            .collect();
        let best = map
            .points
            .iter()
            .filter(|p| p.torque_index == t && p.cell[2] == c)
            .min_by(|a, b| a.value_m().total_cmp(&b.value_m()))
            .ok_or_else(|| anyhow!("no point at {torque} N·m"))?;
        let title = format!(
            "Peak-to-peak loaded TE at {torque} N·m, crowning {:.1} µm: {cfg_name}",
            crowning * 1e6
        );
        let stem = if map.crownings_m.len() > 1 {
            folder.join(format!("relief_map_{}_crowning{c}", torque_tag(torque)))
        } else {
            folder.join(format!("relief_map_{}", torque_tag(torque)))
        };
        save_contour(
            &stem,
            &ContourMap {
                title: &title,
                labels: (
                    "tip relief amount C_a (µm)",
                    "tip relief start diameter (mm)",
                ),
                xs: &xs,
                ys: &ys,
                z: &z,
                z_unit: "µm",
                minimum: (
                    best.amount_m * 1e6,
                    best.start_diameter_m * 1e3,
                    format!(" min {:.3} µm", best.value_m() * 1e6),
                ),
            },
        )?;
        println!("plot: {}.png/.svg", stem.display());
    }
    Ok(())
}

/// The config text with `[modification.pinion]` carrying the point's tip relief (amount, start
/// diameter, shape) and, when `crowning` was mapped, its crowning; a start given as a roll is
/// removed (the diameter replaces it). Everything else stays (`toml_edit`).
///
/// # Errors
/// The text is not TOML, or `[modification]` / `[modification.pinion]` is not a table.
pub fn with_tip_relief(
    text: &str,
    file: &str,
    p: &ReliefPoint,
    shape: ReliefShape,
    crowning: bool,
) -> Result<String> {
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .with_context(|| format!("parsing {file} as TOML"))?;
    let modification = doc
        .entry("modification")
        .or_insert_with(|| {
            let mut t = toml_edit::Table::new();
            t.set_implicit(true);
            toml_edit::Item::Table(t)
        })
        .as_table_like_mut()
        .ok_or_else(|| anyhow!("{file}: [modification] is not a table"))?;
    let pinion = modification
        .entry("pinion")
        .or_insert(toml_edit::Item::Table(toml_edit::Table::new()))
        .as_table_like_mut()
        .ok_or_else(|| anyhow!("{file}: [modification.pinion] is not a table"))?;
    let number = |v: f64| -> Result<toml_edit::Value> {
        format!("{v:e}")
            .parse()
            .map_err(|e| anyhow!("writing {v:e}: {e}"))
    };
    let mut set = |key: &str, value: toml_edit::Value| match pinion
        .get_mut(key)
        .and_then(|i| i.as_value_mut())
    {
        Some(old) => {
            let decor = old.decor().clone();
            *old = value;
            *old.decor_mut() = decor;
        }
        None => {
            pinion.insert(key, toml_edit::Item::Value(value));
        }
    };
    set("tip_relief_m", number(p.amount_m)?);
    set("tip_relief_start_diameter_m", number(p.start_diameter_m)?);
    set(
        "tip_relief_shape",
        toml_edit::Value::from(match shape {
            ReliefShape::Linear => "linear",
            ReliefShape::Parabolic => "parabolic",
        }),
    );
    if crowning {
        set("crowning_m", number(p.crowning_m)?);
    }
    pinion.remove("tip_relief_start_roll_rad");
    Ok(doc.to_string())
}
