//! The sweep presets of `fibernet reproduce`, compiled in: the files of
//! `data/sweeps/` of the same names (`smoke`: CI size; `quick`: every figure
//! and claim in minutes; `paper`: the paper's full grids; `calibrated`: the
//! full grids in the network calibrated on the paper's shear data).

/// Every preset: its name and its sweep file.
pub const PRESETS: [(&str, &str); 4] = [
    ("smoke", include_str!("../../../data/sweeps/smoke.toml")),
    ("quick", include_str!("../../../data/sweeps/quick.toml")),
    ("paper", include_str!("../../../data/sweeps/paper.toml")),
    (
        "calibrated",
        include_str!("../../../data/sweeps/calibrated.toml"),
    ),
];

/// The names of the presets.
pub const NAMES: [&str; 4] = ["smoke", "quick", "paper", "calibrated"];

/// The sweep file of preset `name`, if there is one.
pub fn text(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_are_the_presets_and_each_is_named_as_its_file_says() {
        assert_eq!(NAMES, PRESETS.map(|(n, _)| n));
        for (name, text) in PRESETS {
            let spec = crate::plan::SweepSpec::from_toml(text).unwrap();
            assert_eq!(spec.name(), name);
        }
    }
}
