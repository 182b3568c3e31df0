//! Captions in words for the plots and data files of a `facegear run` folder, from their file
//! names (which each command fixes) and what the run knows: the method of its tables.

/// The float of a stiffness file stem such as `k_mesh_float0.1mm_k_mesh` ("0.1").
fn float_of(stem: &str) -> Option<&str> {
    stem.split("float").nth(1)?.split("mm").next()
}

/// The caption of the plot `stem` (file name without `.png`) of stage `stage` (`geometry`,
/// `stiffness`, `dynamics`); `method` is the tables' method in words ("FE contact").
pub fn plot_caption(stage: &str, stem: &str, method: &str) -> String {
    let on_table = "on the floated table, at the configured speed";
    match (stage, stem) {
        (_, "contact_path") => "Contact path on the face-gear tooth's drive flank: the design's \
             float beside the standard (aligned) mesh, with the tooth's edges"
            .into(),
        (_, "transmission_error") => "Unloaded transmission error Δφ₂ − mean over two mesh \
             cycles for both flanks and the standard mesh; the curves coincide at zero, so \
             they are drawn widest first and alternately dashed"
            .into(),
        (_, "transverse_section") => {
            "Transverse section through the pinion and the face-gear teeth at the contact".into()
        }
        ("stiffness", "float_summary_stiffness") => {
            format!("Mean and peak-to-peak mesh stiffness against the float ({method})")
        }
        ("stiffness", "float_summary_contact") => format!(
            "Face-gear radius of the load centre (mean, smallest, largest over the cycle) \
             against the float ({method})"
        ),
        ("stiffness", s) if s.ends_with("_k_mesh") => match float_of(s) {
            Some(f) => format!(
                "Mesh stiffness k_m over one mesh cycle, float {f} mm ({method}), with its \
                 cycle mean"
            ),
            None => format!("Mesh stiffness k_m over one mesh cycle ({method})"),
        },
        ("stiffness", s) if s.ends_with("_load_share") => match float_of(s) {
            Some(f) => format!(
                "Load share of each pinion tooth over one mesh cycle, float {f} mm ({method})"
            ),
            None => format!("Load share of each pinion tooth over one mesh cycle ({method})"),
        },
        ("dynamics", "phase_plane") => {
            format!("Phase plane of the mesh deflection λ and its rate, {on_table}")
        }
        ("dynamics", "poincare") => {
            format!("Poincaré section: λ and its rate at t = k·T_m, {on_table}")
        }
        ("dynamics", "spectrum") => format!("Amplitude spectrum of λ, {on_table}"),
        ("dynamics", "time_history") => {
            format!("Time history of λ and of the mesh force, {on_table}")
        }
        _ => stem.replace('_', " "),
    }
}

/// What the data file `name` holds, or `None` for files the page does not list (plots).
pub fn file_description(name: &str) -> Option<String> {
    let ext = name.rsplit('.').next().unwrap_or("");
    let what = match (name, ext) {
        (_, "png" | "svg") => return None,
        ("report.json", _) => "design limits, contact ratio, TCA and contact path (SI)",
        ("tca.csv", _) => "unloaded tooth contact analysis over the cycles",
        ("summary.json", _) => "the run's numbers: motion, exponent, amplitudes, dynamic factor",
        ("dynamic_stress.json", _) => {
            "the largest dynamic root stresses and contact pressure of the record, static maxima and ratios (Pa)"
        }
        ("timeseries.csv", _) => "the recorded state over time (SI)",
        ("poincare.csv", _) => "the Poincaré points",
        ("spectrum.csv", _) => "the amplitude spectrum of λ",
        ("float_summary.csv", _) => "one row per float: mean and ripple of k_m, contact",
        ("bifurcation.csv", _) => "one row per Poincaré point: parameter, attractor and λ (m)",
        ("regimes.csv", _) => "one row per parameter value: motion and the numbers behind it",
        ("regime_intervals.csv", _) => "the parameter intervals of equal motion",
        ("final_states.csv", _) => "the final state of each parameter value",
        ("sweep.json", _) => "the sweep's definition (checked by --resume and merge)",
        (_, "stl") => "tooth surface as a closed solid (CAD)",
        (_, "vtk") => "tooth surface as a structured grid (ParaView)",
        (n, "csv") if n.starts_with("k_mesh") => {
            "stiffness table: k_m and the contact over one mesh cycle, metadata in its header"
        }
        (_, "csv") => "tooth surface grid: points, normals, surface parameters",
        _ => "data",
    };
    Some(what.to_string())
}
