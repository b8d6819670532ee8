//! The soil-file loader against malformed, truncated and hostile input: it
//! never panics, an error names the problem on one line, and whatever it
//! accepts is a valid, usable soil.
//!
//! Each property runs `PROPTEST_CASES` cases (4000 by default, the CI
//! run); set it higher for a longer offline run.

use proptest::prelude::*;
use terramech::file::{MAX_FILE_BYTES, SoilFileError};
use terramech::{Preset, Soil, Wheel};

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4000);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// What every outcome must satisfy: an error is one line naming the text;
/// an accepted soil evaluates to finite forces.
fn check(text: &str) -> Result<(), TestCaseError> {
    match Soil::from_toml(text) {
        Ok(soil) => {
            let wheel = Wheel::paper();
            if let Some(wr) = &soil.wong_reece {
                let r = wr.resultants(&wheel, 0.02, 0.2);
                prop_assert!(
                    r.fz().is_finite() && r.fx().is_finite() && r.t_tau.is_finite(),
                    "accepted soil gives non-finite forces: {soil:?}"
                );
            }
            if let Some(ci) = &soil.cone_index {
                let r = ci.evaluate(&wheel, 1000.0, 0.2);
                prop_assert!(r.pull().is_finite(), "accepted soil: {soil:?}");
            }
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(!message.contains('\n'), "multi-line error: {message}");
            prop_assert!(
                message.contains("<text>"),
                "error without its source: {message}"
            );
        }
    }
    Ok(())
}

/// Every preset's file text, the mutations' starting points.
fn valid_text() -> impl Strategy<Value = String> {
    prop::sample::select(Preset::ALL.to_vec()).prop_map(|p| p.soil().to_toml())
}

/// Replacement tokens a hostile or careless file may hold.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just("-inf".to_owned()),
        Just("1e309".to_owned()),
        Just("-0.0".to_owned()),
        Just("\"text\"".to_owned()),
        Just("[1.0, 2.0]".to_owned()),
        Just("{ form = \"bekker\" }".to_owned()),
        Just("[[[[".to_owned()),
        Just("\u{0}".to_owned()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        "[ -~]{0,12}",
    ]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..2048)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn truncated_files_never_panic(text in valid_text(), cut in 0.0..1.0f64) {
        let mut end = (text.len() as f64 * cut) as usize;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        check(&text[..end])?;
    }

    #[test]
    fn mutated_files_never_panic_and_accept_only_valid_soils(
        text in valid_text(),
        edits in prop::collection::vec((0.0..1.0f64, 0usize..24, token()), 1..6),
    ) {
        let mut text = text;
        for (at, remove, insert) in edits {
            let mut start = (text.len() as f64 * at) as usize;
            while !text.is_char_boundary(start) {
                start -= 1;
            }
            let mut end = (start + remove).min(text.len());
            while !text.is_char_boundary(end) {
                end += 1;
            }
            text.replace_range(start..end, &insert);
        }
        check(&text)?;
    }

    #[test]
    fn every_value_of_a_parameter_is_accepted_or_named(
        text in valid_text(),
        value in prop_oneof![any::<f64>(), -1e3..1e7f64],
        which in 0usize..8,
    ) {
        // Replace the value of the `which`-th `key = number` line.
        let lines: Vec<&str> = text.lines().collect();
        let numeric: Vec<usize> = lines
            .iter()
            .enumerate()
            .filter(|(_, l)| l.split_once(" = ").is_some_and(|(_, v)| v.parse::<f64>().is_ok()))
            .map(|(k, _)| k)
            .collect();
        prop_assume!(!numeric.is_empty());
        let line = numeric[which % numeric.len()];
        let key = lines[line].split_once(" = ").unwrap().0.trim().to_owned();
        let mut edited: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
        edited[line] = format!("{key} = {value:?}");
        let edited = edited.join("\n");
        check(&edited)?;
        if let Err(SoilFileError::Parse { message, .. }) = Soil::from_toml(&edited) {
            prop_assert!(message.contains(&key), "the error does not name {key}: {message}");
        }
    }
}

#[test]
fn hostile_nesting_and_size_are_refused_without_a_crash() {
    for text in [
        "[".repeat(60_000),
        format!("a = {}", "[".repeat(60_000)),
        format!("a = {}", "{ b = ".repeat(20_000)),
        "x".repeat(MAX_FILE_BYTES as usize + 1),
    ] {
        assert!(Soil::from_toml(&text).is_err());
    }
}
