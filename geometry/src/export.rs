//! Export of tooth surfaces: STL (binary and ASCII), legacy VTK (STRUCTURED_GRID), CSV grids;
//! closed tooth solids for CAD; and an STL reader (to check what was written).
//!
//! Every file says its frame and units in its header (STL: the 80-byte header or the solid
//! name; VTK: the title line; CSV: `#` comment lines). Files are written atomically (a temporary
//! file in the same folder, then a rename).

use nalgebra::{Vector2, Vector3};
use std::path::Path;

use crate::atomic_write::write_atomic;
use crate::error::{GeometryError, Result};
use crate::face_gear::FaceGearDrive;
use crate::spur::SpurGearDesign;
use crate::surface::ToothSurface;

/// A triangle: three vertices (metres) and its unit normal (out of the material; the vertices
/// wind counter-clockwise seen from outside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// Vertices, metres.
    pub vertices: [Vector3<f64>; 3],
    /// Unit normal.
    pub normal: Vector3<f64>,
}

impl Triangle {
    fn new(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> Self {
        let n = (b - a).cross(&(c - a));
        let len = n.norm();
        Self {
            vertices: [a, b, c],
            normal: if len > 0.0 { n / len } else { Vector3::zeros() },
        }
    }
    fn flipped(self) -> Self {
        let [a, b, c] = self.vertices;
        Self {
            vertices: [a, c, b],
            normal: -self.normal,
        }
    }
}

/// The grid's quads split into triangles, oriented so that each triangle's normal agrees with
/// the surface's outward normals. Degenerate triangles (zero area, as where a row collapses)
/// are dropped.
pub fn surface_triangles(s: &ToothSurface) -> Vec<Triangle> {
    let p = |r: usize, c: usize| Vector3::from(s.points_m[s.index(r, c)]);
    let n = |r: usize, c: usize| Vector3::from(s.normals[s.index(r, c)]);
    let mut out = Vec::with_capacity(2 * s.rows * s.cols);
    for r in 0..s.rows.saturating_sub(1) {
        for c in 0..s.cols.saturating_sub(1) {
            let avg = n(r, c) + n(r + 1, c) + n(r, c + 1) + n(r + 1, c + 1);
            for t in [
                Triangle::new(p(r, c), p(r + 1, c), p(r + 1, c + 1)),
                Triangle::new(p(r, c), p(r + 1, c + 1), p(r, c + 1)),
            ] {
                if t.normal.norm() == 0.0 {
                    continue;
                }
                out.push(if t.normal.dot(&avg) < 0.0 {
                    t.flipped()
                } else {
                    t
                });
            }
        }
    }
    out
}

/// A closed, outward-oriented triangulation of one tooth as a solid: the surface grid, plus a
/// base below it: each row's end points are carried into the body by `down` (for a face gear,
/// −z by a depth; for a spur gear, radially inward), joined by the base, and the two end
/// sections (first and last row) are capped. `to2d` maps a point of an end section into that
/// section's plane (ear clipping triangulates it there).
pub fn closed_tooth_mesh(
    s: &ToothSurface,
    down: &dyn Fn(Vector3<f64>) -> Vector3<f64>,
    to2d: &dyn Fn(Vector3<f64>) -> Vector2<f64>,
) -> Vec<Triangle> {
    // Each row as a closed loop: the section, then its two ends carried down.
    let rows: Vec<Vec<Vector3<f64>>> = (0..s.rows)
        .map(|r| {
            let mut v: Vec<Vector3<f64>> = (0..s.cols)
                .map(|c| Vector3::from(s.points_m[s.index(r, c)]))
                .collect();
            let (first, last) = (v[0], v[v.len() - 1]);
            v.push(down(last));
            v.push(down(first));
            v
        })
        .collect();
    let m = rows[0].len();
    let mut side = Vec::with_capacity(2 * s.rows * m);
    for r in 0..s.rows - 1 {
        for c in 0..m {
            let c1 = (c + 1) % m;
            side.push(Triangle::new(rows[r][c], rows[r + 1][c], rows[r + 1][c1]));
            side.push(Triangle::new(rows[r][c], rows[r + 1][c1], rows[r][c1]));
        }
    }
    // Orient the side walls by the surface normals (all were built with one winding).
    let (mut agree, mut total) = (0.0, 0.0);
    for r in 0..s.rows - 1 {
        for c in 0..s.cols - 1 {
            let t = &side[2 * (r * m + c)];
            agree += t.normal.dot(&Vector3::from(s.normals[s.index(r, c)]));
            total += 1.0;
        }
    }
    if total > 0.0 && agree < 0.0 {
        side = side.into_iter().map(Triangle::flipped).collect();
    }
    side.retain(|t| t.normal.norm() > 0.0);
    // Caps, facing away from the neighbouring row.
    for (r, toward) in [(0, 1), (s.rows - 1, s.rows - 2)] {
        let loop3 = &rows[r];
        let poly: Vec<Vector2<f64>> = loop3.iter().map(|p| to2d(*p)).collect();
        let inward = rows[toward][0] - rows[r][0];
        for [a, b, c] in ear_clip(&poly) {
            let t = Triangle::new(loop3[a], loop3[b], loop3[c]);
            if t.normal.norm() == 0.0 {
                continue;
            }
            side.push(if t.normal.dot(&inward) > 0.0 {
                t.flipped()
            } else {
                t
            });
        }
    }
    side
}

/// Ear-clipping triangulation of a simple polygon (either orientation); returns index triples.
pub fn ear_clip(poly: &[Vector2<f64>]) -> Vec<[usize; 3]> {
    let n = poly.len();
    let mut out = Vec::with_capacity(n.saturating_sub(2));
    if n < 3 {
        return out;
    }
    let area: f64 = (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    let orient = if area >= 0.0 { 1.0 } else { -1.0 };
    let cross = |o: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut idx: Vec<usize> = (0..n).collect();
    let mut guard = 0;
    while idx.len() > 3 && guard < 10 * n * n {
        guard += 1;
        let k = idx.len();
        let mut clipped = false;
        for i in 0..k {
            let (ia, ib, ic) = (idx[(i + k - 1) % k], idx[i], idx[(i + 1) % k]);
            let (a, b, c) = (poly[ia], poly[ib], poly[ic]);
            let turn = orient * cross(a, b, c);
            if turn <= 0.0 {
                continue;
            }
            let contains = idx.iter().any(|&j| {
                if j == ia || j == ib || j == ic {
                    return false;
                }
                let p = poly[j];
                orient * cross(a, b, p) >= 0.0
                    && orient * cross(b, c, p) >= 0.0
                    && orient * cross(c, a, p) >= 0.0
            });
            if contains {
                continue;
            }
            out.push([ia, ib, ic]);
            idx.remove(i);
            clipped = true;
            break;
        }
        if !clipped {
            // Only collinear runs remain: remove the flattest vertex.
            let i = (0..k)
                .min_by(|&i, &j| {
                    let t = |i: usize| {
                        cross(
                            poly[idx[(i + k - 1) % k]],
                            poly[idx[i]],
                            poly[idx[(i + 1) % k]],
                        )
                        .abs()
                    };
                    t(i).total_cmp(&t(j))
                })
                .unwrap_or(0);
            idx.remove(i);
        }
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// The 80-byte header of a binary STL file: `facegear <name>; <frame>` (truncated).
fn stl_header(name: &str, frame: &str) -> [u8; 80] {
    let text = format!("facegear {name}; {frame}");
    let mut h = [b' '; 80];
    for (i, b) in text.bytes().take(80).enumerate() {
        h[i] = b;
    }
    h
}

/// Writes a binary STL (little-endian, f32 as the format requires; metres).
///
/// # Errors
/// [`GeometryError::Write`].
pub fn write_stl_binary(path: &Path, name: &str, frame: &str, tris: &[Triangle]) -> Result<()> {
    let mut buf = Vec::with_capacity(84 + 50 * tris.len());
    buf.extend_from_slice(&stl_header(name, frame));
    buf.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        for v in std::iter::once(&t.normal).chain(t.vertices.iter()) {
            for k in 0..3 {
                buf.extend_from_slice(&(v[k] as f32).to_le_bytes());
            }
        }
        buf.extend_from_slice(&0u16.to_le_bytes());
    }
    write_atomic(path, &buf)
}

/// Writes an ASCII STL (metres; the frame in a comment-free solid name).
///
/// # Errors
/// [`GeometryError::Write`].
pub fn write_stl_ascii(path: &Path, name: &str, frame: &str, tris: &[Triangle]) -> Result<()> {
    let solid = format!("facegear_{name}");
    let mut s = format!("solid {solid} units metres; {frame}\n");
    for t in tris {
        s += &format!(
            "  facet normal {:e} {:e} {:e}\n    outer loop\n",
            t.normal.x, t.normal.y, t.normal.z
        );
        for v in &t.vertices {
            s += &format!("      vertex {:e} {:e} {:e}\n", v.x, v.y, v.z);
        }
        s += "    endloop\n  endfacet\n";
    }
    s += &format!("endsolid {solid}\n");
    write_atomic(path, s.as_bytes())
}

/// Reads an STL file, binary or ASCII.
///
/// # Errors
/// [`GeometryError::Io`] if unreadable, [`GeometryError::Parse`] if malformed.
pub fn read_stl(path: &Path) -> Result<Vec<Triangle>> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| GeometryError::Io {
        file: file.clone(),
        source,
    })?;
    let parse_err = |message: String| GeometryError::Parse {
        file: file.clone(),
        message,
    };
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * n {
            let f = |o: usize| {
                f64::from(f32::from_le_bytes([
                    bytes[o],
                    bytes[o + 1],
                    bytes[o + 2],
                    bytes[o + 3],
                ]))
            };
            let v = |o: usize| Vector3::new(f(o), f(o + 4), f(o + 8));
            return Ok((0..n)
                .map(|i| {
                    let o = 84 + 50 * i;
                    Triangle {
                        normal: v(o),
                        vertices: [v(o + 12), v(o + 24), v(o + 36)],
                    }
                })
                .collect());
        }
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| parse_err(format!("neither binary nor ASCII STL: {e}")))?;
    let mut out = Vec::new();
    let mut normal = Vector3::zeros();
    let mut verts = Vec::with_capacity(3);
    for line in text.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        let num = |i: usize| -> Result<f64> {
            w.get(i)
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or_else(|| parse_err(format!("bad number in line `{line}`")))
        };
        match w.first().copied() {
            Some("facet") => normal = Vector3::new(num(2)?, num(3)?, num(4)?),
            Some("vertex") => verts.push(Vector3::new(num(1)?, num(2)?, num(3)?)),
            Some("endfacet") => {
                if verts.len() != 3 {
                    return Err(parse_err(format!("a facet with {} vertices", verts.len())));
                }
                out.push(Triangle {
                    vertices: [verts[0], verts[1], verts[2]],
                    normal,
                });
                verts.clear();
            }
            _ => {}
        }
    }
    Ok(out)
}

/// Writes a tooth surface as a legacy VTK STRUCTURED_GRID (ASCII) with point data `normals`
/// (out of the material), `region` (0 root, 1 fillet, 2 flank, 3 top land), `side` (0 left,
/// 1 right) and the two surface parameters. The title line states the frame and units.
///
/// # Errors
/// [`GeometryError::Write`].
pub fn write_vtk_structured_grid(path: &Path, s: &ToothSurface) -> Result<()> {
    let mut title = format!("facegear {}; units metres; frame {}", s.name, s.frame);
    title.truncate(255);
    let title = title.replace('\n', " ");
    let n = s.points_m.len();
    let mut t = format!(
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS {} {} 1\nPOINTS {n} double\n",
        s.cols, s.rows
    );
    for p in &s.points_m {
        t += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    t += &format!("POINT_DATA {n}\nNORMALS normals double\n");
    for v in &s.normals {
        t += &format!("{} {} {}\n", v[0], v[1], v[2]);
    }
    t += "SCALARS region int 1\nLOOKUP_TABLE default\n";
    for r in &s.regions {
        t += &format!("{}\n", r.code());
    }
    t += "SCALARS side int 1\nLOOKUP_TABLE default\n";
    for sd in &s.sides {
        t += if *sd == crate::spur::ToothSide::Left {
            "0\n"
        } else {
            "1\n"
        };
    }
    for (k, name) in s.param_names.iter().enumerate() {
        t += &format!("SCALARS {name} double 1\nLOOKUP_TABLE default\n");
        for p in &s.params {
            t += &format!("{}\n", p[k]);
        }
    }
    write_atomic(path, t.as_bytes())
}

/// Writes a tooth surface as a CSV grid: `#` header lines (name, frame, units, grid size), then
/// columns `x_m,y_m,z_m,nx,ny,nz,<param 1>,<param 2>,region,side,row,col`.
///
/// # Errors
/// [`GeometryError::Write`].
pub fn write_surface_csv(path: &Path, s: &ToothSurface) -> Result<()> {
    let mut t = format!(
        "# facegear tooth surface: {}\n# frame: {}\n# units: positions in metres, normals are unit vectors pointing out of the material, angles in radians\n# grid: {} rows x {} cols, row-major; region 0 root, 1 fillet, 2 flank, 3 top_land\n",
        s.name, s.frame, s.rows, s.cols
    );
    t += &format!(
        "x_m,y_m,z_m,nx,ny,nz,{},{},region,side,row,col\n",
        s.param_names[0], s.param_names[1]
    );
    for r in 0..s.rows {
        for c in 0..s.cols {
            let i = s.index(r, c);
            let (p, n, q) = (s.points_m[i], s.normals[i], s.params[i]);
            let side = if s.sides[i] == crate::spur::ToothSide::Left {
                "left"
            } else {
                "right"
            };
            t += &format!(
                "{},{},{},{},{},{},{},{},{},{side},{r},{c}\n",
                p[0],
                p[1],
                p[2],
                n[0],
                n[1],
                n[2],
                q[0],
                q[1],
                serde_region(s.regions[i])
            );
        }
    }
    write_atomic(path, t.as_bytes())
}

fn serde_region(r: crate::surface::SurfaceRegion) -> &'static str {
    use crate::surface::SurfaceRegion::*;
    match r {
        Root => "root",
        Fillet => "fillet",
        Flank => "flank",
        TopLand => "top_land",
    }
}

/// Volume enclosed by a closed triangulation, by the divergence theorem (positive when the
/// triangles are oriented outward), m³.
pub fn enclosed_volume_m3(tris: &[Triangle]) -> f64 {
    tris.iter()
        .map(|t| t.vertices[0].dot(&t.vertices[1].cross(&t.vertices[2])) / 6.0)
        .sum()
}

impl FaceGearDrive {
    /// A closed solid of one face-gear tooth from its surface (see
    /// [`FaceGearDrive::face_tooth_surface`]): the section ends carried one module below the
    /// root, the end sections at the inner and outer radius capped. S_2, metres.
    pub fn face_tooth_solid(&self, surface: &ToothSurface) -> Vec<Triangle> {
        let h = self.shaper.module_m;
        closed_tooth_mesh(
            surface,
            &|p: Vector3<f64>| p - h * Vector3::z(),
            &|p: Vector3<f64>| Vector2::new(p.xy().norm() * p.y.atan2(p.x), p.z),
        )
    }
}

impl SpurGearDesign {
    /// A closed solid of one tooth from its surface (see [`SpurGearDesign::tooth_surface`]):
    /// the section ends carried one module radially inward, the end faces z = ±b/2 capped.
    /// The gear's own frame, metres.
    pub fn tooth_solid(&self, surface: &ToothSurface) -> Vec<Triangle> {
        let h = self.module_m;
        closed_tooth_mesh(
            surface,
            &|p: Vector3<f64>| {
                let r = p.xy().norm();
                Vector3::new(p.x * (1.0 - h / r), p.y * (1.0 - h / r), p.z)
            },
            &|p: Vector3<f64>| Vector2::new(p.x, p.y),
        )
    }
}
