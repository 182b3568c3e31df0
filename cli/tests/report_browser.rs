//! The `index.html` of `facegear run` as a reader meets it: every link and picture resolves in
//! the folder, and headless Chromium (Debian `chromium`) loads the page without console
//! messages and decodes every image. The browser part is skipped, saying why, where Chromium
//! is not installed (`.ci/run` installs it).

use std::process::Command;

/// The values of `attr="…"` in the page, in order.
fn attribute_values(page: &str, attr: &str) -> Vec<String> {
    let key = format!("{attr}=\"");
    page.split(&key)
        .skip(1)
        .filter_map(|p| p.split('"').next())
        .map(|v| v.replace("&amp;", "&"))
        .collect()
}

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser"].into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

#[test]
fn the_run_page_resolves_every_link_and_renders_every_image_in_chromium() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let out = crate::analytic_run::analytic_run();
    let page = std::fs::read_to_string(out.join("index.html")).expect("index.html");

    // Every link and picture resolves to a file of the folder; the data files are linked.
    let hrefs = attribute_values(&page, "href");
    let srcs = attribute_values(&page, "src");
    for target in hrefs.iter().chain(&srcs).filter(|t| !t.starts_with('#')) {
        assert!(
            out.join(target).is_file(),
            "index.html links a missing {target}"
        );
    }
    for data in [
        "geometry/report.json",
        "stiffness/float_summary.csv",
        "dynamics/summary.json",
        "bifurcation-speed-floated/regimes.csv",
    ] {
        assert!(hrefs.iter().any(|h| h == data), "{data} is not linked");
    }
    // The summary is a table with units, not pasted JSON.
    assert!(!page.contains("summary.json: {"), "summary pasted as JSON");
    assert!(page.contains("<td>dynamic factor</td>"));
    // Captions are words, not file stems.
    for caption in page.split("<figcaption>").skip(1) {
        let text = caption.split('<').next().unwrap_or_default();
        let stem_like = text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.');
        assert!(!stem_like && text.len() > 30, "caption `{text}`");
    }

    let Some(browser) = chromium() else {
        println!("SKIPPED the browser check: no chromium on PATH (Debian package chromium)");
        return;
    };
    // A copy of the page beside it with a script that records, after load, every image that
    // did not decode; --dump-dom prints the DOM once the page has loaded.
    let check = page.replace(
        "</body>",
        "<script>window.addEventListener('load',()=>{const bad=[...document.images]\
         .filter(i=>!(i.complete&&i.naturalWidth>0)).map(i=>i.getAttribute('src'));\
         document.body.setAttribute('data-undecoded',bad.length+':'+bad.join(','));});\
         </script></body>",
    );
    let check_path = out.join("browser-check.html");
    std::fs::write(&check_path, check).expect("write the check page");
    let profile = tmp.path().join("chromium-profile");
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--allow-file-access-from-files",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=15000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", check_path.display()))
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&o.stdout);
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "chromium failed: {log}");
    let images = srcs.len();
    assert!(images >= 10, "only {images} images on the page");
    assert!(
        dom.contains("data-undecoded=\"0:\""),
        "images that did not decode: {}",
        dom.split("data-undecoded=\"")
            .nth(1)
            .and_then(|d| d.split('"').next())
            .unwrap_or("(the check did not run)")
    );
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "console messages: {console:?}");
}
