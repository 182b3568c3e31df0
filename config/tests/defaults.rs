//! `facegear config --defaults` (config::defaults): the defaults are a valid config showing
//! every key of every section.

use config::defaults::defaults_toml;
use config::schema::sections;

#[test]
fn the_defaults_are_a_valid_config_with_every_key() {
    let text = defaults_toml().expect("defaults");
    let c = config::ConfigFile::from_text(&text, std::path::Path::new("defaults.toml"))
        .expect("the defaults are a valid config");
    assert!(matches!(c.design(), geometry::Design::FaceGear(_)));
    // The defaults are those of the structs.
    assert_eq!(c.fem, fem::params::FemSection::default());
    assert_eq!(c.run, config::RunSection::default());
    // Every key of every section is shown (set or commented out).
    for sec in sections() {
        if sec.name == "gear" {
            continue;
        }
        let subs = if sec.subsections.is_empty() {
            vec![sec]
        } else {
            sec.subsections
        };
        for s in subs {
            for key in &s.keys {
                assert!(
                    text.lines().any(|l| l.starts_with(&format!("{key} = "))
                        || l.starts_with(&format!("# {key} ="))),
                    "[{}] {key} not shown",
                    s.name
                );
            }
        }
    }
    assert!(text.contains("positions = 20  # default"), "{text}");
    assert!(text.contains("module_m = 0.0025  # required"), "{text}");
}
