//! The README's commands split into groups that share no file, so that `documented_commands`
//! runs the groups side by side (the commands of a group in the README's order): a command that
//! reads what another wrote is in that command's group.

use std::collections::HashMap;

/// The files a bash line names: its words that are paths outside `examples/` and `data/` (the
/// scratch folder's inputs, which no command writes), each keyed by its output folder, the first
/// two components of an `out/` path (`out/float/k_mesh_float0.1mm.csv` → `out/float`; a
/// command's `--out out/float` and a later `--table out/float/…` share it), or by the whole
/// word (`seed-errors.toml`, `bad.toml`).
fn files(line: &str) -> Vec<String> {
    line.split_whitespace()
        .map(|w| w.trim_matches(|c| c == '\'' || c == '"'))
        .filter(|w| {
            let named = w.contains('/') || w.ends_with(".toml") || w.ends_with(".csv");
            named && !w.starts_with('-') && !w.starts_with("examples/") && !w.starts_with("data/")
        })
        .map(|w| match w.strip_prefix("out/") {
            Some(rest) => format!("out/{}", rest.split('/').next().unwrap_or("")),
            None => w.to_string(),
        })
        .collect()
}

/// The indices of `lines` in groups that share no file ([`files`]), each group in the lines'
/// order; groups ordered by their first line.
pub(crate) fn independent_groups(lines: &[&str]) -> Vec<Vec<usize>> {
    // Union-find over the lines: a file joins every line that names it.
    let mut parent: Vec<usize> = (0..lines.len()).collect();
    fn find(parent: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while parent[r] != r {
            r = parent[r];
        }
        parent[i] = r;
        r
    }
    let mut first_with: HashMap<String, usize> = HashMap::new();
    for (i, line) in lines.iter().enumerate() {
        for f in files(line) {
            let j = *first_with.entry(f).or_insert(i);
            let (a, b) = (find(&mut parent, i), find(&mut parent, j));
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut group_of: HashMap<usize, usize> = HashMap::new();
    for i in 0..lines.len() {
        let root = find(&mut parent, i);
        let g = *group_of.entry(root).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(i);
    }
    groups
}

#[test]
fn a_command_that_reads_an_output_joins_its_writer() {
    let lines = [
        "facegear stiffness --config examples/a.toml --out out/float --positions 8",
        "cp examples/b.toml out/b.toml",
        "facegear dynamics --config examples/a.toml --table examples/t.csv --out out/d",
        "printf '\\n[errors]\\n' >> out/b.toml",
        "facegear dynamics --config examples/a.toml --table out/float/k_mesh_float0.1mm.csv --out out/dyn",
        "facegear stiffness --config out/b.toml --out out/iso6/k",
        "facegear bifurcation --table out/iso6/k/k_mesh_torque400Nm.csv --out out/iso6/speed",
    ];
    assert_eq!(
        independent_groups(&lines),
        vec![vec![0, 4], vec![1, 3, 5, 6], vec![2]]
    );
}
