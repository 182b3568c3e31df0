//! Tests of `cli::param_arg`.

use clap::ValueEnum;
use cli::param_arg::*;
use dynamics::ModelParam;

/// The command-line spelling of every value is the library's name of its parameter.
#[test]
fn names_agree_with_the_library() {
    for arg in ParamArg::value_variants() {
        let name = arg
            .to_possible_value()
            .expect("visible")
            .get_name()
            .to_string();
        assert_eq!(name, arg.param().name());
    }
    assert_eq!(ParamArg::value_variants().len(), ModelParam::ALL.len());
}
