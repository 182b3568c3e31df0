//! [`TableMeta`] as `# key: value` lines: the one place that names the keys.
//!
//! ```text
//! # schema_version: 2                       always first; absent: schema 1 (earlier versions)
//! # source: … / version: … / method: fe / method_detail: … / design: examples/seed.toml
//! # pinion_teeth: 25 / module_m: 0.0047 / pinion_pitch_radius_m: … / pinion_base_radius_m: …
//! # pressure_angle_rad: …                   the design summary: all five or none
//! # float_offset_m / pinion_torque_n_m / model / sector_teeth / element / mesh_pinion / mesh_gear
//! # flank_patches / contact_grid / positions / cycles (only when ≠ 1) / units / k_mesh_definition
//! # contact_ratio / mean_k_mesh_n_per_m / pitch_point_pair_stiffness_n_per_m
//! # load_centre_radius_m / slice_width_m / bore_radius_ratio / phase_origin / wall_time_s
//! # … the extras, in their order
//! ```
//!
//! Numbers are written in their shortest form that reads back to the same `f64` (`1e-4`,
//! `400`, `0.205`), so write → read is lossless. A mesh is `N nodes, E elements, D free dofs`,
//! the patches `P pinion, G gear`, the units `column unit (note), …`. Schema 1 spelled the face
//! gear's mesh `mesh_face_gear` and gave the method in words (`fe: hex8 …`); both still read.
//! A key given twice must agree with itself, a number must parse and be finite, a declared unit
//! of a known column must be the contract's ([`crate::columns`]).

use crate::columns;
use crate::error::{Result, TableError};
use crate::meta::{
    ColumnUnit, DesignSummary, MeshSize, TableMeta, TableMethod, MAX_CYCLES, SCHEMA_VERSION,
};

/// The shortest decimal text of `v` that parses back to `v` (exponent form for very small or
/// large magnitudes: `1e-4`, `3.1e8`; plain otherwise: `400`, `0.205`).
pub fn number_text(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-3..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn mesh_text(m: &MeshSize) -> String {
    format!(
        "{} nodes, {} elements, {} free dofs",
        m.nodes, m.elements, m.free_dofs
    )
}

/// `column unit (note), …` of [`TableMeta::units`].
pub fn units_text(units: &[ColumnUnit]) -> String {
    units
        .iter()
        .map(|u| {
            let mut s = u.column.clone();
            for part in [Some(&u.unit).filter(|x| !x.is_empty()), u.note.as_ref()]
                .into_iter()
                .flatten()
            {
                s.push(' ');
                s.push_str(part);
            }
            s
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Splits `column unit (note), …` into its entries (commas inside parentheses do not split).
pub fn parse_units(text: &str) -> Vec<ColumnUnit> {
    let mut entries = Vec::new();
    let (mut depth, mut start) = (0i32, 0usize);
    for (i, c) in text.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ',' if depth <= 0 => {
                entries.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    entries.push(&text[start..]);
    entries
        .into_iter()
        .map(str::trim)
        .filter(|e| !e.is_empty())
        .map(|e| {
            let mut parts = e.splitn(3, char::is_whitespace);
            let column = parts.next().unwrap_or_default().to_string();
            let unit = parts.next().unwrap_or_default().trim().to_string();
            let note = parts
                .next()
                .map(|n| n.trim().to_string())
                .filter(|n| !n.is_empty());
            ColumnUnit { column, unit, note }
        })
        .collect()
}

impl TableMeta {
    /// The metadata as `(key, value)` lines, in the order of the module doc (the writer puts
    /// each on a `# key: value` line; an empty key is a `# value` comment).
    pub fn to_lines(&self) -> Vec<(String, String)> {
        let mut out: Vec<(String, String)> = Vec::new();
        let mut put = |k: &str, v: Option<String>| {
            if let Some(v) = v {
                out.push((k.to_string(), v));
            }
        };
        let num = |v: Option<f64>| v.map(number_text);
        put("schema_version", Some(SCHEMA_VERSION.to_string()));
        put("source", self.source.clone());
        put("version", self.tool_version.clone());
        put("method", Some(self.method.name().to_string()));
        put("method_detail", self.method_detail.clone());
        put("design", self.design_file.clone());
        if let Some(d) = &self.design {
            put("pinion_teeth", Some(d.pinion_teeth.to_string()));
            put("module_m", Some(number_text(d.module_m)));
            put(
                "pinion_pitch_radius_m",
                Some(number_text(d.pinion_pitch_radius_m)),
            );
            put(
                "pinion_base_radius_m",
                Some(number_text(d.pinion_base_radius_m)),
            );
            put(
                "pressure_angle_rad",
                Some(number_text(d.pressure_angle_rad)),
            );
        }
        put("float_offset_m", num(self.float_offset_m));
        put("pinion_torque_n_m", num(self.pinion_torque_n_m));
        put("model", self.body_model.clone());
        put("sector_teeth", self.sector_teeth.map(|n| n.to_string()));
        put("element", self.element.clone());
        put("mesh_pinion", self.mesh_pinion.as_ref().map(mesh_text));
        put("mesh_gear", self.mesh_gear.as_ref().map(mesh_text));
        put(
            "flank_patches",
            self.flank_patches
                .map(|[p, g]| format!("{p} pinion, {g} gear")),
        );
        put("contact_grid", self.contact_grid.clone());
        put("positions", self.positions.map(|n| n.to_string()));
        put(
            "cycles",
            (self.cycles != 1).then(|| self.cycles.to_string()),
        );
        put(
            "units",
            (!self.units.is_empty()).then(|| units_text(&self.units)),
        );
        put("k_mesh_definition", self.k_mesh_definition.clone());
        put("contact_ratio", num(self.contact_ratio));
        put("mean_k_mesh_n_per_m", num(self.mean_k_mesh_n_per_m));
        put(
            "pitch_point_pair_stiffness_n_per_m",
            num(self.pitch_point_pair_stiffness_n_per_m),
        );
        put("load_centre_radius_m", num(self.load_centre_radius_m));
        put("slice_width_m", num(self.slice_width_m));
        put("bore_radius_ratio", num(self.bore_radius_ratio));
        put("phase_origin", self.phase_origin.clone());
        put("wall_time_s", num(self.wall_time_s));
        out.extend(self.extras.iter().cloned());
        out
    }

    /// Reads the metadata from its `(key, value)` lines in file order; `file` names the table
    /// in errors.
    ///
    /// # Errors
    /// [`TableError::MetaValue`] for a value that is not what its key holds (a number that does
    /// not parse or is not finite, a count that is not a non-negative integer, a method not in
    /// [`TableMethod::ALL`] under schema 2); [`TableError::MetaConflict`] for a key given twice
    /// with different values; [`TableError::BadCycles`]; [`TableError::DesignIncomplete`];
    /// [`TableError::UnitMismatch`]; [`TableError::SchemaTooNew`].
    pub fn from_lines(lines: &[(String, String)], file: &str) -> Result<Self> {
        let bad = |key: &str, value: &str, valid: &str| TableError::MetaValue {
            file: file.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            valid: valid.to_string(),
        };
        // A key given twice: the same value is tolerated (tables of earlier versions repeated
        // `float_offset_m`), a different one is an error.
        let mut seen: Vec<(&str, &str)> = Vec::new();
        for (k, v) in lines.iter().filter(|(k, _)| !k.is_empty()) {
            let k = if k == "mesh_face_gear" {
                "mesh_gear"
            } else {
                k
            };
            match seen.iter().find(|(s, _)| *s == k) {
                Some((_, first)) if first != v => {
                    return Err(TableError::MetaConflict {
                        file: file.to_string(),
                        key: k.to_string(),
                        first: first.to_string(),
                        second: v.clone(),
                    })
                }
                Some(_) => {}
                None => seen.push((k, v)),
            }
        }
        let get = |key: &str| seen.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
        let schema_version = match get("schema_version") {
            None => 1,
            Some(v) => {
                let n: u32 = v
                    .parse()
                    .ok()
                    .filter(|n| *n >= 1)
                    .ok_or_else(|| bad("schema_version", v, "a positive integer"))?;
                if n > SCHEMA_VERSION {
                    return Err(TableError::SchemaTooNew {
                        file: file.to_string(),
                        found: n,
                        supported: SCHEMA_VERSION,
                    });
                }
                n
            }
        };
        let text = |key: &str| get(key).map(str::to_string);
        let number = |key: &str| -> Result<Option<f64>> {
            get(key)
                .map(|v| {
                    v.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| bad(key, v, "a finite number"))
                })
                .transpose()
        };
        let count = |key: &str| -> Result<Option<usize>> {
            get(key)
                .map(|v| {
                    v.parse::<usize>()
                        .map_err(|_| bad(key, v, "a non-negative integer"))
                })
                .transpose()
        };
        let mut meta = TableMeta::new(TableMethod::User);
        meta.schema_version = schema_version;
        meta.source = text("source");
        meta.tool_version = text("version");
        meta.method_detail = text("method_detail");
        if let Some(m) = get("method") {
            if schema_version >= 2 {
                meta.method = TableMethod::from_name(m).ok_or_else(|| {
                    bad("method", m, "one of fe, analytic, iso6336, synthetic, user")
                })?;
            } else {
                // Schema 1 gave the method in words, its first word the method (`fe: hex8 …`,
                // `analytic slices: …`, `synthetic`); the words are kept as the detail.
                let word = m
                    .split(|c: char| c == ':' || c.is_whitespace())
                    .next()
                    .unwrap_or_default()
                    .to_ascii_lowercase();
                meta.method = TableMethod::from_name(&word).unwrap_or(TableMethod::User);
                if m != word || meta.method == TableMethod::User {
                    meta.method_detail = meta.method_detail.or_else(|| Some(m.to_string()));
                }
            }
        } else if schema_version == 1 {
            // Schema 1 tables of `facegear stiffness` name the method in their source.
            meta.method = get("source")
                .and_then(|s| s.split_once("--method "))
                .and_then(|(_, m)| m.split_whitespace().next())
                .and_then(TableMethod::from_name)
                .unwrap_or(TableMethod::User);
        }
        meta.design_file = text("design");
        let present: Vec<&str> = DESIGN_KEYS
            .into_iter()
            .filter(|k| get(k).is_some())
            .collect();
        if !present.is_empty() {
            if let Some(missing) = DESIGN_KEYS.into_iter().find(|k| get(k).is_none()) {
                return Err(TableError::DesignIncomplete {
                    file: file.to_string(),
                    present: present[0].to_string(),
                    missing: missing.to_string(),
                });
            }
            let teeth = get("pinion_teeth").unwrap_or_default();
            meta.design = Some(DesignSummary {
                pinion_teeth: teeth
                    .parse()
                    .ok()
                    .filter(|n| *n >= 1)
                    .ok_or_else(|| bad("pinion_teeth", teeth, "a positive integer"))?,
                module_m: number("module_m")?.unwrap_or_default(),
                pinion_pitch_radius_m: number("pinion_pitch_radius_m")?.unwrap_or_default(),
                pinion_base_radius_m: number("pinion_base_radius_m")?.unwrap_or_default(),
                pressure_angle_rad: number("pressure_angle_rad")?.unwrap_or_default(),
            });
        }
        meta.float_offset_m = number("float_offset_m")?;
        meta.pinion_torque_n_m = number("pinion_torque_n_m")?;
        meta.body_model = text("model");
        meta.sector_teeth = count("sector_teeth")?;
        meta.element = text("element");
        let mesh = |key: &str| -> Result<Option<MeshSize>> {
            get(key)
                .map(|v| {
                    parse_mesh(v).ok_or_else(|| bad(key, v, "`N nodes, E elements, D free dofs`"))
                })
                .transpose()
        };
        meta.mesh_pinion = mesh("mesh_pinion")?;
        meta.mesh_gear = mesh("mesh_gear")?;
        meta.flank_patches = get("flank_patches")
            .map(|v| parse_patches(v).ok_or_else(|| bad("flank_patches", v, "`P pinion, G gear`")))
            .transpose()?;
        meta.contact_grid = text("contact_grid");
        meta.positions = count("positions")?;
        if let Some(v) = get("cycles") {
            meta.cycles = v
                .parse::<usize>()
                .ok()
                .filter(|c| (1..=MAX_CYCLES).contains(c))
                .ok_or_else(|| TableError::BadCycles {
                    file: file.to_string(),
                    value: v.to_string(),
                })?;
        }
        meta.units = get("units").map(parse_units).unwrap_or_default();
        for u in &meta.units {
            let expected = match u.column.strip_suffix('*') {
                Some(prefix) if prefix.starts_with(columns::LOAD_SHARE_PREFIX) => Some("1"),
                Some(_) => None,
                None => columns::unit_of(&u.column),
            };
            if let Some(expected) = expected.filter(|e| !u.unit.is_empty() && u.unit != *e) {
                return Err(TableError::UnitMismatch {
                    file: file.to_string(),
                    column: u.column.clone(),
                    declared: u.unit.clone(),
                    expected: expected.to_string(),
                });
            }
        }
        meta.k_mesh_definition = text("k_mesh_definition");
        meta.contact_ratio = number("contact_ratio")?;
        meta.mean_k_mesh_n_per_m = number("mean_k_mesh_n_per_m")?;
        meta.pitch_point_pair_stiffness_n_per_m = number("pitch_point_pair_stiffness_n_per_m")?;
        meta.load_centre_radius_m = number("load_centre_radius_m")?;
        meta.slice_width_m = number("slice_width_m")?;
        meta.bore_radius_ratio = number("bore_radius_ratio")?;
        meta.phase_origin = text("phase_origin");
        meta.wall_time_s = number("wall_time_s")?;
        // Everything else, in file order (repeats of a typed key were checked above).
        meta.extras = lines
            .iter()
            .filter(|(k, _)| k.is_empty() || !TYPED_KEYS.contains(&k.as_str()))
            .cloned()
            .collect();
        Ok(meta)
    }
}

/// The design summary's keys.
const DESIGN_KEYS: [&str; 5] = [
    "pinion_teeth",
    "module_m",
    "pinion_pitch_radius_m",
    "pinion_base_radius_m",
    "pressure_angle_rad",
];

/// Every key [`TableMeta`] reads into a typed field (`mesh_face_gear`: schema 1's `mesh_gear`).
pub const TYPED_KEYS: [&str; 33] = [
    "schema_version",
    "source",
    "version",
    "method",
    "method_detail",
    "design",
    "pinion_teeth",
    "module_m",
    "pinion_pitch_radius_m",
    "pinion_base_radius_m",
    "pressure_angle_rad",
    "float_offset_m",
    "pinion_torque_n_m",
    "model",
    "sector_teeth",
    "element",
    "mesh_pinion",
    "mesh_gear",
    "mesh_face_gear",
    "flank_patches",
    "contact_grid",
    "positions",
    "cycles",
    "units",
    "k_mesh_definition",
    "contact_ratio",
    "mean_k_mesh_n_per_m",
    "pitch_point_pair_stiffness_n_per_m",
    "load_centre_radius_m",
    "slice_width_m",
    "bore_radius_ratio",
    "phase_origin",
    "wall_time_s",
];

/// `N nodes, E elements, D free dofs`.
fn parse_mesh(text: &str) -> Option<MeshSize> {
    let mut n = [0usize; 3];
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return None;
    }
    for ((part, label), slot) in parts
        .iter()
        .zip(["nodes", "elements", "free dofs"])
        .zip(&mut n)
    {
        let (num, rest) = part.split_once(' ')?;
        if rest.trim() != label {
            return None;
        }
        *slot = num.parse().ok()?;
    }
    Some(MeshSize {
        nodes: n[0],
        elements: n[1],
        free_dofs: n[2],
    })
}

/// `P pinion, G gear` (schema 1: `G face gear`).
fn parse_patches(text: &str) -> Option<[usize; 2]> {
    let (p, g) = text.split_once(',')?;
    let first = |s: &str, label: &str| -> Option<usize> {
        let (num, rest) = s.trim().split_once(' ')?;
        rest.trim().ends_with(label).then_some(())?;
        num.parse().ok()
    };
    Some([first(p, "pinion")?, first(g, "gear")?])
}
