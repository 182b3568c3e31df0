//! Every command the README shows and every subcommand's `--help` example runs as written, on a
//! small case.
//!
//! The commands are taken from the text itself: the README's indented lines that start with
//! `facegear`, `$ facegear` or `cargo run --release -p facegear-cli --` (continuation lines
//! joined), together with the `cp`/`printf`/`sed` lines of the same blocks that make the configs
//! they use; the `--help` text's closing `Example` lines. Each runs through `bash` in a scratch folder
//! that holds `examples/` (copied, with coarser tooth meshes where an example sets none) and
//! `data/` (linked) from the repository, so the paths are the README's own
//! (`examples/…`, `data/…`, `out/…`) and the outputs never land in the source tree; a command
//! that reads what an earlier one wrote (`dynamics --table out/float/k_mesh_float0.1mm.csv`)
//! runs after it, in the README's order, and the groups of commands that share no file run on
//! two threads ([`crate::documented_groups`]).
//!
//! The reduction keeps each command's method and files and shrinks only its counts, to keep the
//! test's CI cost small (see [`crate::documented_reduce::reduce`]): sweeps to 3 values, maps to
//! 3 × 2 cells, `run` to 4 mesh positions (a map with `--curves` over more than 1500 rpm also to
//! its first 500 rpm: the curves continue each row's branch over the whole range) and
//! `stiffness` to 8 (the loaded-TE study of several torques needs more than 6) and a list of
//! more than two torques to its last two, `continue` to two branches (branch switching still
//! runs once), `float-equilibrium` to 8 positions per float,
//! `run`'s sweeps to one start, `bench`'s sweep to 4 values and its map to 3 × 2 (its fixed
//! single-core timing stays), `relief-map` to 2 × 2 cells at 8 positions; the example configs'
//! FE meshes are coarser ([`crate::coarse_seed::COARSE_FEM_KEYS`]). A `--help` example that
//! the README shows as well runs once, in the README's test. The `$ facegear` lines are the README's
//! error examples: their `bad.toml` is made from the seed config as the line's comment says
//! and the printed error must start as the README shows it (up to its `...`). `ccx` steps and the
//! CalculiX cross-check (minutes of ccx per position) run only where `ccx` is installed and
//! `FACEGEAR_TEST_CCX=1`; otherwise the `ccx` steps are listed as skipped and a cross-check's
//! config is only checked (`facegear config --check`); `sbatch` lines are the Slurm
//! round trip's (`.ci/slurm-roundtrip`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::documented_groups::independent_groups;
use crate::documented_reduce::{copy_examples, drop_shadowed_coarse_keys, reduce};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .canonicalize()
        .expect("the repository root")
}

/// A scratch folder with `examples/` (copied with coarser tooth meshes, [`copy_examples`]) and
/// `data/` (linked) from the repository (unless `bare`) and a `bin/` folder whose `facegear` is
/// the binary under test.
fn scratch_folder(bare: bool) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    if !bare {
        copy_examples(&dir.path().join("examples"));
        std::os::unix::fs::symlink(root().join("data"), dir.path().join("data")).expect("link");
    }
    let bin = dir.path().join("bin");
    std::fs::create_dir(&bin).expect("bin folder");
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_facegear"), bin.join("facegear"))
        .expect("link the binary");
    dir
}

/// [`scratch_folder`] with the repository's `examples/` and `data/`.
fn scratch() -> tempfile::TempDir {
    scratch_folder(false)
}

/// Splits a command line into words as the shell does for the quoting the documents use
/// (`'…'`, `"…"`); operators (`>`, `&&`) and a trailing `# comment` are words of their own.
fn words(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut has = false;
    for c in line.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '\'' || c == '"' => {
                quote = Some(c);
                has = true;
            }
            None if c.is_whitespace() => {
                if has || !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                has = false;
            }
            None => cur.push(c),
        }
    }
    if has || !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Quotes a word for bash.
fn quoted(word: &str) -> String {
    if word
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "-_./,=:".contains(c))
    {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// One document command: its text as written and the bash line that runs it.
#[derive(Clone)]
struct Runnable {
    written: String,
    line: String,
    /// The start of the error the README prints for it (`$ facegear` lines), if any.
    expect_error: Option<String>,
}

/// The bash line of a written command: `facegear`'s words reduced, the rest as written; `None`
/// with the reason when it is skipped here.
fn runnable(written: &str, ccx: bool) -> Result<String, String> {
    let mut text = written.trim().to_string();
    if let Some(rest) = text.strip_prefix("cargo run --release -p facegear-cli -- ") {
        text = format!("facegear {rest}");
    }
    let all = words(&text);
    let end = all
        .iter()
        .position(|w| w == "&&" || w == ">" || w.starts_with('#'))
        .unwrap_or(all.len());
    let (cmd, tail) = all.split_at(end);
    if cmd.first().map(String::as_str) != Some("facegear") {
        return Ok(text);
    }
    let mut args = cmd[1..].to_vec();
    if args.first().map(String::as_str) == Some("crosscheck") && !ccx {
        // Its config is still read and checked, so a README block that makes a config for
        // the cross-check cannot rot unseen.
        let config = args
            .iter()
            .position(|a| a == "--config")
            .and_then(|i| args.get(i + 1))
            .ok_or("a crosscheck without --config")?;
        eprintln!(
            "  (the CalculiX cross-check `{written}` takes minutes of ccx per position: only its \
             config is checked here; FACEGEAR_TEST_CCX=1 with ccx installed runs it)"
        );
        return Ok(format!("facegear config --check {}", quoted(config)));
    }
    reduce(&mut args);
    let mut line = std::iter::once("facegear".to_string())
        .chain(args.iter().map(|a| quoted(a)))
        .collect::<Vec<_>>()
        .join(" ");
    let tail: Vec<&String> = tail.iter().take_while(|w| !w.starts_with('#')).collect();
    match tail.first().map(|w| w.as_str()) {
        Some(">") => {
            line.push_str(" > ");
            line.push_str(&quoted(tail.get(1).map(|w| w.as_str()).unwrap_or("")));
        }
        Some("&&") if !ccx => {
            eprintln!("  (skipped here: the ccx step of `{written}`; FACEGEAR_TEST_CCX=1 with ccx installed runs it)");
        }
        Some("&&") => {
            line.push_str(" && ");
            line.push_str(
                &tail[1..]
                    .iter()
                    .map(|w| quoted(w))
                    .collect::<Vec<_>>()
                    .join(" "),
            );
        }
        _ => {}
    }
    Ok(line)
}

/// The config a README error example names as `bad.toml`: the seed config with the change its
/// comment states (`# [fem] position = 8`: the key added to the section; `# [misalignement]`:
/// the section renamed).
fn bad_config(comment: &str) -> String {
    let seed = std::fs::read_to_string(root().join("examples/seed-helicopter.toml"))
        .expect("the seed config");
    let c = comment.trim_start_matches('#').trim();
    let (section, key) = match c.split_once(']') {
        Some((s, k)) => (format!("{s}]"), k.trim().to_string()),
        None => panic!("the README's error example comment `{comment}` names no section"),
    };
    if key.is_empty() {
        // A misspelled section: the nearest real one renamed.
        let wrong = section.trim_matches(|c| c == '[' || c == ']');
        let right = [
            "misalignment",
            "fem",
            "operating",
            "dynamics",
            "pair",
            "tooth",
        ]
        .into_iter()
        .min_by_key(|s| strsim_distance(s, wrong))
        .expect("a section");
        seed.replacen(&format!("[{right}]"), &section, 1)
    } else {
        seed.replacen(&section, &format!("{section}\n{key}"), 1)
    }
}

/// The number of differing characters of two names (enough to pick the misspelled section).
fn strsim_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let sub = prev[j - 1] + usize::from(a[i - 1] != b[j - 1]);
            cur[j] = sub.min(prev[j] + 1).min(cur[j - 1] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The README's commands in order, continuation lines joined.
fn readme_commands(text: &str) -> Vec<(String, Option<String>)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i];
        let indented = l.starts_with("    ");
        let t = l.trim();
        let is_cmd = indented
            && (t.starts_with("facegear ")
                || t.starts_with("$ facegear ")
                || t.starts_with("cargo run --release -p facegear-cli -- ")
                || t.starts_with("cp examples/")
                || (t.starts_with("sed ") && t.contains(" > "))
                || (t.starts_with("printf ") && t.contains(">> ")));
        if !is_cmd {
            i += 1;
            continue;
        }
        let mut cmd = t.to_string();
        while cmd.ends_with('\\') && i + 1 < lines.len() {
            cmd.pop();
            i += 1;
            cmd.push(' ');
            cmd.push_str(lines[i].trim());
        }
        // An error example is followed by the error it prints.
        let shown = cmd.starts_with("$ ").then(|| {
            lines
                .get(i + 1)
                .map(|n| n.trim().to_string())
                .unwrap_or_default()
        });
        out.push((cmd, shown));
        i += 1;
    }
    out
}

/// Runs the commands in order in `dir`; returns the failures.
fn run_all(dir: &Path, cmds: &[Runnable]) -> Vec<String> {
    let path = format!(
        "{}:{}",
        dir.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let mut failures = Vec::new();
    for c in cmds {
        let t = Instant::now();
        let o = Command::new("bash")
            .args(["-c", &c.line])
            .current_dir(dir)
            .env("PATH", &path)
            .output()
            .expect("bash runs");
        let stderr = String::from_utf8_lossy(&o.stderr);
        eprintln!("{:6.1} s  {}", t.elapsed().as_secs_f64(), c.line);
        if !c.line.starts_with("facegear ") {
            if let Some((_, file)) = c.line.rsplit_once('>') {
                let file = file.trim();
                if file.ends_with(".toml") {
                    drop_shadowed_coarse_keys(&dir.join(file));
                }
            }
        }
        match &c.expect_error {
            Some(shown) => {
                let want = shown.split("...").next().unwrap_or(shown).trim_end();
                let got = stderr.lines().last().unwrap_or("");
                if o.status.success() || !got.starts_with(want) {
                    failures.push(format!(
                        "`{}` should fail with `{shown}`, printed: {stderr}",
                        c.written
                    ));
                }
            }
            None if !o.status.success() => failures.push(format!(
                "`{}` (run as `{}`) failed: {stderr}",
                c.written, c.line
            )),
            None => {}
        }
    }
    failures
}

fn ccx_enabled() -> bool {
    let installed = Command::new("ccx")
        .arg("-v")
        .output()
        .map(|o| o.status.success() || !o.stdout.is_empty())
        .unwrap_or(false);
    installed && std::env::var("FACEGEAR_TEST_CCX").as_deref() == Ok("1")
}

#[test]
fn every_readme_command_runs_as_written_on_a_small_case() {
    let t0 = Instant::now();
    let text = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let ccx = ccx_enabled();
    let dir = scratch();
    let mut cmds = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (written, shown) in readme_commands(&text) {
        let (body, expect_error) = match written.strip_prefix("$ ") {
            Some(body) => {
                let comment = body.split_once('#').map(|(_, c)| c).unwrap_or("");
                std::fs::write(dir.path().join("bad.toml"), bad_config(comment)).expect("bad.toml");
                (body.to_string(), shown)
            }
            None => (written.clone(), None),
        };
        match runnable(&body, ccx) {
            Ok(line) => {
                // The same command twice (the README's first line and the `run` section) runs
                // once: the second would be refused by the folder the first wrote.
                if expect_error.is_none() && !seen.insert(line.clone()) {
                    continue;
                }
                // An error example runs now, against the bad.toml made for it.
                if expect_error.is_some() {
                    let f = run_all(
                        dir.path(),
                        &[Runnable {
                            written: written.clone(),
                            line,
                            expect_error,
                        }],
                    );
                    assert!(f.is_empty(), "{}", f.join("\n"));
                    continue;
                }
                cmds.push(Runnable {
                    written,
                    line,
                    expect_error: None,
                });
            }
            Err(why) => eprintln!("  (skipped here: `{written}`: {why})"),
        }
    }
    assert!(
        cmds.len() >= 20,
        "only {} README commands found: has the README's command layout changed?",
        cmds.len()
    );
    // The groups that share no file run on two threads, the longest groups first (by count).
    // `out/` exists as it does for a reader who ran the README's first command (a `cp … out/x`
    // of one group must not wait for another group's first output).
    std::fs::create_dir_all(dir.path().join("out")).expect("out/");
    let lines: Vec<&str> = cmds.iter().map(|c| c.line.as_str()).collect();
    let mut groups = independent_groups(&lines);
    groups.sort_by_key(|g| std::cmp::Reverse(g.len()));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failures: Vec<String> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    let mut failed = Vec::new();
                    loop {
                        let g = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(group) = groups.get(g) else {
                            return failed;
                        };
                        let part: Vec<Runnable> = group.iter().map(|&i| cmds[i].clone()).collect();
                        failed.extend(run_all(dir.path(), &part));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    eprintln!(
        "{} README commands in {} independent groups in {:.1} s",
        cmds.len(),
        groups.len(),
        t0.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The subcommands `facegear --help` lists.
fn subcommands() -> Vec<String> {
    let o = Command::new(env!("CARGO_BIN_EXE_facegear"))
        .arg("--help")
        .output()
        .expect("facegear --help");
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    text.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect()
}

/// The closing example of a `--help` text: the lines after its last `Example` heading,
/// continuation lines joined. Panics when the help does not end with one.
fn help_example(cmd: &str, help: &str) -> Vec<String> {
    let lines: Vec<&str> = help.trim_end().lines().collect();
    let start = lines
        .iter()
        .rposition(|l| l.starts_with("Example"))
        .unwrap_or_else(|| panic!("`facegear {cmd} --help` has no Example section:\n{help}"));
    let mut out: Vec<String> = Vec::new();
    let mut joined = String::new();
    for l in &lines[start + 1..] {
        assert!(
            l.starts_with("  "),
            "`facegear {cmd} --help` does not end with its example (line `{l}`)"
        );
        joined.push_str(l.trim().trim_end_matches('\\'));
        if l.trim_end().ends_with('\\') {
            joined.push(' ');
        } else {
            out.push(std::mem::take(&mut joined));
        }
    }
    assert!(
        !out.is_empty()
            && out
                .iter()
                .any(|c| c.starts_with(&format!("facegear {cmd} "))),
        "`facegear {cmd} --help`'s example does not run `facegear {cmd}`: {out:?}"
    );
    out
}

/// The bash lines [`every_readme_command_runs_as_written_on_a_small_case`] runs (its error
/// examples aside).
fn readme_lines(ccx: bool) -> std::collections::HashSet<String> {
    let text = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    readme_commands(&text)
        .into_iter()
        .filter(|(written, _)| !written.starts_with("$ "))
        .filter_map(|(written, _)| runnable(&written, ccx).ok())
        .collect()
}

#[test]
fn every_help_example_runs_as_written_on_a_small_case() {
    let t0 = Instant::now();
    let cmds = subcommands();
    assert!(cmds.len() >= 15, "subcommands: {cmds:?}");
    let ccx = ccx_enabled();
    // A subcommand whose every example line the README shows too (reduced alike) is run by the
    // README's test, in the same kind of scratch folder: not twice (`run`'s example alone is a
    // minute of CI).
    let in_readme = readme_lines(ccx);
    let mut failures = Vec::new();
    for cmd in &cmds {
        let o = Command::new(env!("CARGO_BIN_EXE_facegear"))
            .args([cmd.as_str(), "--help"])
            .output()
            .expect("facegear CMD --help");
        let help = String::from_utf8_lossy(&o.stdout).to_string();
        let mut runs = Vec::new();
        for written in help_example(cmd, &help) {
            match runnable(&written, ccx) {
                Ok(line) => runs.push(Runnable {
                    written,
                    line,
                    expect_error: None,
                }),
                Err(why) => eprintln!("  (skipped here: `{written}`: {why})"),
            }
        }
        if !runs.is_empty() && runs.iter().all(|r| in_readme.contains(&r.line)) {
            eprintln!(
                "  (`facegear {cmd}`'s example is a README command: the README's test runs it)"
            );
            continue;
        }
        // Each subcommand's example in a folder of its own (two examples write `out/…` alike);
        // `bench` in one without the repository's files, as its help says it runs anywhere.
        let dir = scratch_folder(cmd == "bench");
        failures.extend(run_all(dir.path(), &runs));
    }
    eprintln!(
        "{} subcommands' help examples in {:.1} s",
        cmds.len(),
        t0.elapsed().as_secs_f64()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn the_shell_words_and_the_reduction_keep_what_the_document_wrote() {
    assert_eq!(
        words(r#"facegear stiffness --float-mm "0, 0.1" --out out/f # c"#),
        [
            "facegear",
            "stiffness",
            "--float-mm",
            "0, 0.1",
            "--out",
            "out/f",
            "#",
            "c"
        ]
    );
    let line = runnable(
        "facegear bifurcation --param speed-rpm --from 1000 --to 12000 --steps 300 --out out/s",
        false,
    )
    .expect("runs");
    assert_eq!(
        line,
        "facegear bifurcation --param speed-rpm --from 1000 --to 12000 --steps 3 --out out/s"
    );
    let line = runnable(
        "facegear config --defaults > all-keys.toml     # every key",
        false,
    )
    .expect("runs");
    assert_eq!(line, "facegear config --defaults > all-keys.toml");
    let line = runnable(
        "facegear relief-map --config c.toml --amount-m 0:40e-6:10 --start-diameter-m 61e-3:66e-3:10 --positions 32 --out out/r",
        false,
    )
    .expect("runs");
    assert_eq!(
        line,
        "facegear relief-map --config c.toml --amount-m 0:40e-6:2 --start-diameter-m 61e-3:66e-3:2 --positions 8 --out out/r"
    );
    let bad = bad_config("# [fem] position = 8");
    assert!(bad.contains("[fem]\nposition = 8"));
    let bad = bad_config("# [misalignement]");
    assert!(bad.contains("[misalignement]") && !bad.contains("[misalignment]"));
}
