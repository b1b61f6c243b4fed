//! Property tests of the case parser and resolver: whatever the input, an error or a case, never a
//! panic; and every error on a resolved section names a field.

use dispmix_cli::case::Case;
use dispmix_cli::stages::dem::DemSettings;
use dispmix_cli::stages::fpt::FptSettings;
use dispmix_cli::stages::pbe::PbeSettings;
use proptest::prelude::*;

/// Keys the case file knows, plus a few it does not.
const KEYS: &[&str] = &[
    "classes",
    "initial_size",
    "initial_concentration",
    "kernel",
    "method",
    "rtol",
    "atol",
    "times_count",
    "t_start",
    "t_end",
    "hamaker",
    "primary_radius",
    "source",
    "fr_prefactor",
    "exponent",
    "kf",
    "df",
    "table_sigma",
    "table_frequency",
    "interpolation",
    "out_of_range",
    "stress_min",
    "stress_max",
    "count",
    "estimator",
    "resamples",
    "confidence",
    "seed",
    "sizes",
    "structures",
    "orientations",
    "viscosity",
    "dt",
    "far_field_refresh",
    "flow",
    "stress_rate",
    "initial_stress",
    "confirm_steps",
    "hold_steps",
    "max_time",
    "record_every",
    "snapshot_every",
    "bogus",
];

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<i64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| if v.is_finite() {
            format!("{v:e}")
        } else {
            "nan".into()
        }),
        Just("inf".to_string()),
        Just("-0.0".to_string()),
        "[a-z-]{0,12}".prop_map(|s| format!("\"{s}\"")),
        prop::collection::vec(-1e3f64..1e3, 0..5).prop_map(|v| {
            format!(
                "[{}]",
                v.iter()
                    .map(|x| format!("{x:e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }),
        Just("true".to_string()),
    ]
}

fn line() -> impl Strategy<Value = String> {
    (prop::sample::select(KEYS), value()).prop_map(|(k, v)| format!("{k} = {v}"))
}

fn case_text() -> impl Strategy<Value = String> {
    let section = prop::sample::select(vec![
        "[pbe]",
        "[pbe.rates]",
        "[fpt]",
        "[dem]",
        "[dem.ramp]",
        "[flow]",
    ]);
    prop::collection::vec((section, prop::collection::vec(line(), 0..6)), 0..4).prop_map(|secs| {
        let mut seen = std::collections::HashSet::new();
        secs.into_iter()
            .filter(|(s, _)| seen.insert(*s))
            .map(|(s, lines)| {
                let mut keys = std::collections::HashSet::new();
                let body: Vec<String> = lines
                    .into_iter()
                    .filter(|l| keys.insert(l.split(" = ").next().unwrap().to_string()))
                    .collect();
                format!("{s}\n{}\n", body.join("\n"))
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// Arbitrary bytes never panic the parser.
    #[test]
    fn arbitrary_text_never_panics(text in ".{0,200}") {
        let _ = Case::from_toml(&text, "fuzz");
    }

    /// Plausible case files parse or fail cleanly, and resolving them never panics; a resolver
    /// error names its section.
    #[test]
    fn structured_cases_never_panic(text in case_text()) {
        if let Ok(case) = Case::from_toml(&text, "fuzz") {
            if let Err(e) = PbeSettings::resolve(&case.pbe) {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("pbe.") || msg.contains("cannot read"), "{}", msg);
            }
            if let Err(e) = FptSettings::resolve(&case.fpt) {
                prop_assert!(e.to_string().starts_with("fpt."), "{}", e);
            }
            if let Err(e) = DemSettings::resolve(&case.dem) {
                prop_assert!(e.to_string().starts_with("dem."), "{}", e);
            }
        }
    }
}
