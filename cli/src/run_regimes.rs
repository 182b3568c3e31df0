//! The regime stage of `facegear run`: the P1 branch continued over the speed range on the
//! floated and the standard table (with branch switching at period doublings, drawn over that
//! table's speed sweep), and the regime maps speed × support stiffness (floated table) and
//! speed × float (the run's tables), each as a report section with its numbers. The stages get
//! the config and the tables in memory and hand back their results
//! ([`dynamics::run_report`]), from which the sections are drawn: nothing is read back.

use std::path::Path;

use anyhow::{Context, Result};
use dynamics::{
    class_counts, ContinuationOutcome, ContinuationSummary, MapClasses, TableContinuation,
};

use crate::commands::continue_branch::{self, ContinueArgs};
use crate::commands::dynamics::{inputs_from, IntegrationArgs};
use crate::commands::regime_map::{self, MapInputs, RegimeMapArgs};
use crate::commands::stiffness::WrittenTable;
use crate::config::{ConfigFile, RunSection};
use crate::html_report::{significant, Section};
use crate::param_arg::ParamArg;

/// What the stage needs from the run.
pub struct RegimeStage<'a> {
    /// The run's config (its copy, when `run` changed the torque).
    pub config: &'a ConfigFile,
    /// The run's output folder.
    pub out: &'a Path,
    /// `[run]`.
    pub run: RunSection,
    /// The run's integration flags (for the maps).
    pub integration: &'a IntegrationArgs,
    /// The (label, table, float in mm) of each table of the run: floated first.
    pub tables: Vec<(&'static str, WrittenTable, f64)>,
    /// The Poincaré points (speed in rpm, λ in m) of the speed sweep on each table, by label:
    /// drawn under that table's continued branches.
    pub speed_points: &'a [(&'static str, Vec<(f64, f64)>)],
}

/// What the stage found, with its report sections.
pub struct RegimeResults {
    /// The report sections, continuations first.
    pub sections: Vec<Section>,
    /// The continuation of each table (empty when `[run] continuation` is off).
    pub continuations: Vec<TableContinuation>,
    /// The classes of each map (empty without maps).
    pub maps: Vec<MapClasses>,
}

/// Runs the continuation and the maps and returns what they found with their report sections.
/// A continuation that fails (the branch is lost) does not stop the run: its section says why
/// and it writes no files.
///
/// # Errors
/// A failing map or a file error.
pub fn run_regime_stage(stage: &RegimeStage<'_>) -> Result<RegimeResults> {
    let mut sections = Vec::new();
    let mut continuations = Vec::new();
    let mut maps = Vec::new();
    let r = stage.run;
    if r.continuation {
        for (label, table, float_mm) in &stage.tables {
            let (section, found) = continuation_section(stage, label, table, *float_mm)?;
            sections.push(section);
            continuations.push(found);
        }
    }
    if r.map_speed_steps >= 2 {
        let (floated_label, floated, float_mm) = &stage.tables[0];
        let dir = stage.out.join("regime-map-speed-support");
        let inputs =
            MapInputs::one_table(stage.config, floated.path.clone(), floated.table.clone())?;
        let args = RegimeMapArgs {
            config: stage.config.path.clone(),
            table: Some(floated.path.clone()),
            tables: None,
            x: ParamArg::SpeedRpm,
            x_from: r.speed_from_rpm,
            x_to: r.speed_to_rpm,
            x_steps: r.map_speed_steps,
            y: Some(ParamArg::PinionSupportStiffness),
            y_from: Some(r.support_stiffness_from_n_per_m),
            y_to: Some(r.support_stiffness_to_n_per_m),
            y_steps: Some(r.map_support_steps),
            shard: None,
            resume: false,
            force: true,
            curves: false,
            colour_by: regime_map::ColourBy::Class,
            integration: stage.integration.clone(),
            out: dir.clone(),
        };
        let cells = regime_map::run_with(args, inputs)
            .context("stage regime map (speed × support stiffness)")?;
        let heading = format!(
            "Regime map: speed × support stiffness, {floated_label} mesh ({float_mm:.3} mm)"
        );
        let classes = MapClasses {
            map: heading.clone(),
            classes: class_counts(&cells),
        };
        sections.push(map_section(stage.out, &dir, &classes));
        maps.push(classes);
        if stage.tables.len() > 1 {
            let dir = stage.out.join("regime-map-speed-float");
            let list: Vec<String> = stage
                .tables
                .iter()
                .map(|t| t.1.path.display().to_string())
                .collect();
            let given = stage
                .tables
                .iter()
                .map(|t| (t.1.path.clone(), t.1.table.clone()))
                .collect();
            // A stage that fails here reads as the map command's `--tables` check would.
            let inputs = MapInputs::float_axis(stage.config, given)
                .context("stage regime map (speed × float)")?;
            let args = RegimeMapArgs {
                config: stage.config.path.clone(),
                table: None,
                tables: Some(list.join(",")),
                x: ParamArg::SpeedRpm,
                x_from: r.speed_from_rpm,
                x_to: r.speed_to_rpm,
                x_steps: r.map_speed_steps,
                y: None,
                y_from: None,
                y_to: None,
                y_steps: None,
                shard: None,
                resume: false,
                force: true,
                curves: false,
                colour_by: regime_map::ColourBy::Class,
                integration: stage.integration.clone(),
                out: dir.clone(),
            };
            let cells =
                regime_map::run_with(args, inputs).context("stage regime map (speed × float)")?;
            let classes = MapClasses {
                map: "Regime map: speed × float (the run's tables)".to_string(),
                classes: class_counts(&cells),
            };
            sections.push(map_section(stage.out, &dir, &classes));
            maps.push(classes);
        }
    }
    Ok(RegimeResults {
        sections,
        continuations,
        maps,
    })
}

fn rel(out: &Path, p: &Path) -> String {
    p.strip_prefix(out)
        .map(|r| r.display().to_string())
        .unwrap_or_else(|_| p.display().to_string())
}

fn continuation_section(
    stage: &RegimeStage<'_>,
    label: &str,
    table: &WrittenTable,
    float_mm: f64,
) -> Result<(Section, TableContinuation)> {
    let r = stage.run;
    let dir = stage.out.join(format!("continue-speed-{label}"));
    let heading = format!("Continued branches: speed, {label} mesh ({float_mm:.3} mm)");
    let guide = "The P1 orbit shot at the first speed and continued by pseudo-arclength over the \
                 speed range, each point's stability from its Floquet multipliers; folds, \
                 period doublings (with the 2n-branch born there traced too), Neimark–Sacker \
                 points and grazings located to 1e-7 of the speed. A speed range without any \
                 located point is one stable or unstable orbit throughout."
        .to_string();
    let over_sweep = stage
        .speed_points
        .iter()
        .find(|(l, _)| *l == label)
        .map(|(_, points)| points.clone());
    let has_sweep = over_sweep.is_some();
    let (params, table_in) = inputs_from(
        stage.config,
        table.table.clone(),
        &table.path.display().to_string(),
    )?;
    let args = ContinueArgs {
        config: stage.config.path.clone(),
        table: table.path.clone(),
        param: ParamArg::SpeedRpm,
        from: r.speed_from_rpm,
        to: r.speed_to_rpm,
        period: Some(1),
        transient_periods: 300,
        max_step: 0.02,
        // Bounded for the main job: a table whose P1 branch winds through many folds is cut at
        // 1000 points (the branch's `complete` says so); `facegear continue` goes further.
        max_points: 1000,
        max_branches: 3,
        max_period: 8,
        speed_rpm: None,
        // Names the sweep in the picture; its points are handed over in memory (`run_with`),
        // not read back from its folder.
        over_sweep: has_sweep.then(|| stage.out.join(format!("bifurcation-speed-{label}"))),
        out: dir.clone(),
    };
    let result = continue_branch::run_with(&args, params, &table_in, over_sweep);
    let branches = match result {
        Ok(b) => b,
        Err(e) => {
            eprintln!("continuation on the {label} table failed: {e:#}");
            let section = Section {
                heading,
                guide,
                paragraphs: vec![format!(
                    "The continuation failed and wrote nothing: {e:#}. The sweeps above stand on \
                     their own."
                )],
                ..Section::default()
            };
            let found = TableContinuation {
                table: label.to_string(),
                outcome: ContinuationOutcome::Failed(format!("{e:#}")),
            };
            return Ok((section, found));
        }
    };
    let summary = ContinuationSummary::of(&branches);
    let paragraph = format!(
        "{} branch(es); {} located point(s); {:.0} % of the points of all branches are stable.",
        summary.branches,
        summary.points.len(),
        100.0 * summary.stable_share
    );
    let point_rows: Vec<Vec<String>> = summary
        .points
        .iter()
        .map(|p| {
            vec![
                p.kind.clone(),
                significant(p.param_value, 9),
                p.branch.to_string(),
                format!("P{}", p.period_mesh_cycles),
                significant(p.max_abs_multiplier, 9),
            ]
        })
        .collect();
    let mut images = vec![(
        rel(stage.out, &dir.join("branches.png")),
        format!(
            "λ max and min of every continued branch over the speed, {label} mesh ({float_mm:.3} \
             mm): stable solid, unstable dotted, located points marked, ±b grey"
        ),
    )];
    // `continue` draws the branches over the sweep's points when it is given them.
    if has_sweep {
        images.push((
            rel(stage.out, &dir.join("branches_poincare.png")),
            format!(
                "The branches' Poincaré λ over the brute-force speed sweep's, {label} mesh: the \
                 same quantity on both"
            ),
        ));
    }
    let section = Section {
        heading,
        guide,
        paragraphs: vec![paragraph],
        images,
        tables: vec![(
            "located bifurcation points".into(),
            vec![
                "type".into(),
                "speed, rpm".into(),
                "branch".into(),
                "period".into(),
                "max |μ|".into(),
            ],
            point_rows,
        )],
        files: vec![
            (
                rel(stage.out, &dir.join("branches.csv")),
                "one row per branch point: speed, branch, period, stability, λ range, dynamic factor".into(),
            ),
            (
                rel(stage.out, &dir.join("bifurcation_points.csv")),
                "the located points: type, speed, branch, period, bracket".into(),
            ),
            (
                rel(stage.out, &dir.join("branch_summary.csv")),
                "one row per branch: period, parent and where it was switched, how it ended".into(),
            ),
        ],
    };
    let found = TableContinuation {
        table: label.to_string(),
        outcome: ContinuationOutcome::Traced(summary),
    };
    Ok((section, found))
}

fn map_section(out: &Path, dir: &Path, classes: &MapClasses) -> Section {
    let heading = &classes.map;
    Section {
        heading: heading.clone(),
        guide: "Every cell run from rest with the checked labels of the sweeps (a P-n label \
                backed by its Floquet-stable orbit); the dynamic-factor map shows where the \
                resonances lie when every cell has the same class."
            .into(),
        images: vec![
            (
                rel(out, &dir.join("regime_map.png")),
                format!("{heading}: the motion class of each cell"),
            ),
            (
                rel(out, &dir.join("regime_map_dynamic_factor.png")),
                format!("{heading}: the dynamic factor of each cell"),
            ),
        ],
        tables: vec![(
            "cells per class".into(),
            vec!["class".into(), "cells".into()],
            classes
                .classes
                .iter()
                .map(|c| vec![c.class.clone(), c.cells.to_string()])
                .collect(),
        )],
        files: vec![
            (
                rel(out, &dir.join("regime_map.csv")),
                "one row per cell: the x and y values, class, period, λ₁, contact loss, dynamic factor, max |μ|".into(),
            ),
            (
                rel(out, &dir.join("map.json")),
                "the map's axes, tables and settings (checked by --resume and merge)".into(),
            ),
        ],
        ..Section::default()
    }
}
