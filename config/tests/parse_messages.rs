//! The key and section a TOML parser's message is about (config::error), which the errors name.

use config::error::{key_in_parse_message, section_in_parse_message};

#[test]
fn parser_messages_give_their_key_and_section() {
    let m = "TOML parse error at line 3, column 1\n  |\n3 | [dynamics]\n  | ^\nmissing field `pinion_mass_kg`";
    assert_eq!(key_in_parse_message(m).as_deref(), Some("pinion_mass_kg"));
    assert_eq!(section_in_parse_message(m).as_deref(), Some("dynamics"));
    assert_eq!(
        key_in_parse_message("unknown field `modul`, expected one of").as_deref(),
        Some("modul")
    );
    assert_eq!(key_in_parse_message("no key here"), None);
}
