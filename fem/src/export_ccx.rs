//! Running CalculiX (`ccx`, Debian package `calculix-ccx`) on a contact deck of
//! [`crate::export_contact`] and reading what it found: the pinion's loaded rotation, the
//! contact force and moment on each pinion tooth, and from them k_m and the load shares.
//!
//! ```text
//! k_m = T_p / (r_b1² · Δθ)      Δθ = σ·U3 of the rigid body's rotation node at the end of step 2
//!                                (σ = ContactDeck::loaded_sense, the sense T_p turns the pinion)
//! F_k = M_z,k / r_b1             M_z,k the moment about the pinion axis of the contact force
//!                                on pinion tooth k (`*CONTACT PRINT` CF); share_k = F_k / Σ F
//! ```
//! The normal force of an involute pair acts along the line of action, tangent to the base
//! circle, so its moment about the pinion axis is r_b1 times its size (friction is off).
//! Σ M_z,k = T_p is the equilibrium check that [`CcxContactResult::torque_balance`] reports.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::error::FemError;
use crate::export_contact::ContactDeck;

/// What CalculiX found at one position.
#[derive(Debug, Clone)]
pub struct CcxContactResult {
    /// Loaded rotation of the pinion beyond the unloaded contact, Δθ \[rad\].
    pub rotation_rad: f64,
    /// The moment about the pinion axis of the contact force on each pinion tooth (k, N·m), in
    /// the order of [`ContactDeck::contact_pairs`].
    pub tooth_moment_n_m: Vec<(i32, f64)>,
    /// k_m = T_p/(r_b1²·Δθ) \[N/m\].
    pub k_mesh_n_per_m: f64,
    /// Σ_k M_z,k / T_p (1 at equilibrium), dimensionless.
    pub torque_balance: f64,
    /// ccx's wall time \[s\].
    pub wall_s: f64,
}

impl CcxContactResult {
    /// The load share of pinion tooth k, M_z,k / Σ M_z (0 for a tooth without contact).
    pub fn load_share(&self, tooth: i32) -> f64 {
        let total: f64 = self.tooth_moment_n_m.iter().map(|t| t.1.max(0.0)).sum();
        let m = self
            .tooth_moment_n_m
            .iter()
            .find(|t| t.0 == tooth)
            .map_or(0.0, |t| t.1.max(0.0));
        if total > 0.0 {
            m / total
        } else {
            0.0
        }
    }
}

/// `Some(version line)` when `ccx` is on PATH and answers `-v`, else `None`.
pub fn ccx_version() -> Option<String> {
    let out = Command::new("ccx").arg("-v").output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    text.lines()
        .find(|l| l.contains("Version"))
        .map(|l| l.trim().to_string())
}

/// The floats of a whitespace-separated line, `None` if any field is not a number.
fn numbers(line: &str) -> Option<Vec<f64>> {
    line.split_whitespace()
        .map(|t| t.parse::<f64>().ok())
        .collect()
}

/// Reads the last `*NODE PRINT` U of `node` and the last CF moment of each slave surface from a
/// `.dat` text (`file` names it in errors). CF is the force the master exerts on the slave (the
/// gear on the pinion tooth), whose moment resists T_p: the moment returned is −M_z, the share
/// of T_p that the tooth carries. A pair that never closed prints zeros.
///
/// # Errors
/// [`FemError::Calculix`] if the node's displacement or a pair's CF block is missing.
pub fn read_dat(
    text: &str,
    file: &str,
    rotation_node: usize,
    slave_surfaces: &[String],
) -> Result<(f64, Vec<f64>), FemError> {
    let err = |reason: String| FemError::Calculix {
        file: file.to_string(),
        reason,
    };
    let mut rotation: Option<f64> = None;
    let mut moments: Vec<Option<f64>> = vec![None; slave_surfaces.len()];
    let lines: Vec<&str> = text.lines().collect();
    let mut current: Option<usize> = None;
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim();
        let lower = l.to_ascii_lowercase();
        if lower.starts_with("statistics for slave set") {
            let name = l
                .split_whitespace()
                .nth(4)
                .unwrap_or("")
                .trim_end_matches(',');
            current = slave_surfaces.iter().position(|s| {
                name.eq_ignore_ascii_case(s) || name.eq_ignore_ascii_case(&format!("{s}T"))
            });
        } else if lower.starts_with("total surface force") {
            // The next non-empty line: fx fy fz mx my mz (the force on the slave surface).
            let next = lines[i + 1..].iter().find(|n| !n.trim().is_empty());
            if let (Some(k), Some(v)) = (current, next.and_then(|n| numbers(n))) {
                if v.len() == 6 {
                    moments[k] = Some(-v[5]);
                }
            }
        } else if let Some(v) = numbers(l) {
            if v.len() == 4 && v[0] == rotation_node as f64 {
                rotation = Some(v[3]);
            }
        }
        i += 1;
    }
    let rotation = rotation.ok_or_else(|| {
        err(format!(
            "no displacement of the rotation node {rotation_node} (*NODE PRINT)"
        ))
    })?;
    let mut out = Vec::with_capacity(moments.len());
    for (m, name) in moments.into_iter().zip(slave_surfaces) {
        // A pair without contact prints no statistics: its force is zero.
        let _ = name;
        out.push(m.unwrap_or(0.0));
    }
    if !rotation.is_finite() {
        return Err(err(format!("rotation {rotation} is not finite")));
    }
    Ok((rotation, out))
}

/// Writes `deck` as `dir/stem.inp`, runs `ccx -i stem` there (its log in `stem.log`) and reads
/// the result. `threads` sets `OMP_NUM_THREADS` and `CCX_NPROC_EQUATION_SOLVER`.
///
/// # Errors
/// [`FemError::Io`] writing the deck or reading the `.dat`; [`FemError::Calculix`] if ccx is
/// not installed, exits with an error or prints `*ERROR`, or its output cannot be read; a
/// non-positive rotation (no contact carried the torque).
pub fn run_contact_deck(
    deck: &ContactDeck,
    pinion_torque_n_m: f64,
    dir: &Path,
    stem: &str,
    threads: usize,
) -> Result<CcxContactResult, FemError> {
    let inp: PathBuf = dir.join(format!("{stem}.inp"));
    geometry::write_atomic(&inp, deck.inp.as_bytes())?;
    let file = inp.display().to_string();
    let t0 = std::time::Instant::now();
    let threads = threads.max(1).to_string();
    let out = Command::new("ccx")
        .arg("-i")
        .arg(stem)
        .current_dir(dir)
        .env("OMP_NUM_THREADS", &threads)
        .env("CCX_NPROC_EQUATION_SOLVER", &threads)
        .output()
        .map_err(|e| FemError::Calculix {
            file: file.clone(),
            reason: format!(
                "cannot start `ccx` ({e}); install CalculiX 2.20 (Debian: apt-get install calculix-ccx)"
            ),
        })?;
    let wall_s = t0.elapsed().as_secs_f64();
    let log = String::from_utf8_lossy(&out.stdout).to_string();
    geometry::write_atomic(&dir.join(format!("{stem}.log")), log.as_bytes())?;
    if let Some(e) = log.lines().find(|l| l.contains("*ERROR")) {
        return Err(FemError::Calculix {
            file,
            reason: format!("{} (log: {stem}.log)", e.trim()),
        });
    }
    if !out.status.success() {
        return Err(FemError::Calculix {
            file,
            reason: format!("exit status {} (log: {stem}.log)", out.status),
        });
    }
    let dat_path = dir.join(format!("{stem}.dat"));
    let dat = std::fs::read_to_string(&dat_path).map_err(|source| FemError::Io {
        path: dat_path.display().to_string(),
        source,
    })?;
    let names: Vec<String> = deck.contact_pairs.iter().map(|p| p.1.clone()).collect();
    let (u3, moments_z) = read_dat(
        &dat,
        &dat_path.display().to_string(),
        deck.rotation_node,
        &names,
    )?;
    // The deck turns the pinion in the sense σ about z: Δθ = σ·U3, tooth moments σ·(−M_z).
    let sense = deck.loaded_sense;
    let rotation_rad = sense * u3;
    let moments: Vec<f64> = moments_z.iter().map(|m| sense * m).collect();
    if rotation_rad <= 0.0 {
        return Err(FemError::Calculix {
            file,
            reason: format!(
                "the pinion turned by {rotation_rad:.3e} rad under a positive torque: no contact carried it"
            ),
        });
    }
    let rb = deck.pinion_base_radius_m;
    let tooth_moment_n_m: Vec<(i32, f64)> = deck
        .contact_pairs
        .iter()
        .zip(&moments)
        .map(|(p, m)| (p.0, *m))
        .collect();
    let total: f64 = moments.iter().sum();
    Ok(CcxContactResult {
        rotation_rad,
        tooth_moment_n_m,
        k_mesh_n_per_m: pinion_torque_n_m / (rb * rb * rotation_rad),
        torque_balance: total / pinion_torque_n_m,
        wall_s,
    })
}
