//! The registry of scene kinds: each kind's name, written once. A scene
//! file's `kind`, the `kind` attribute of a result file's scene group and
//! every dispatch on a kind go through [`Kind`]; a new kind is a variant
//! here, its [`super::SceneSpec`] variant and its module.

/// A kind of scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A random network around one or two contracting cells (`cell`, the
    /// kind of a scene file without `kind`).
    Cell,
    /// A frame given node by node in the JSON network format (`network`;
    /// not a scene file's kind).
    Network,
    /// A random network box pulled (`stretch`).
    Stretch,
    /// A square random network box sheared (`shear`).
    Shear,
    /// One fiber (`fiber`).
    Fiber,
    /// The cells in a neo-Hookean sheet (`neo_hookean`).
    NeoHookean,
}

impl Kind {
    /// Every kind.
    pub const ALL: [Kind; 6] = [
        Kind::Cell,
        Kind::Network,
        Kind::Stretch,
        Kind::Shear,
        Kind::Fiber,
        Kind::NeoHookean,
    ];

    /// The kinds a scene file may name (all but `network`).
    pub const IN_FILES: [Kind; 5] = [
        Kind::Cell,
        Kind::Stretch,
        Kind::Shear,
        Kind::Fiber,
        Kind::NeoHookean,
    ];

    /// The kind of a scene file without `kind`.
    pub const DEFAULT: Kind = Kind::Cell;

    /// The kind's name in scene files and result files.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Cell => "cell",
            Kind::Network => "network",
            Kind::Stretch => "stretch",
            Kind::Shear => "shear",
            Kind::Fiber => "fiber",
            Kind::NeoHookean => "neo_hookean",
        }
    }

    /// The kind named `name`, if any.
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The names of the kinds a scene file may name, comma separated.
    pub fn file_names() -> String {
        Kind::IN_FILES.map(Kind::name).join(", ")
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_distinct() {
        for k in Kind::ALL {
            assert_eq!(Kind::from_name(k.name()), Some(k));
        }
        let mut names: Vec<&str> = Kind::ALL.map(Kind::name).to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Kind::ALL.len());
        assert_eq!(Kind::from_name("Cell"), None);
        assert_eq!(
            Kind::file_names(),
            "cell, stretch, shear, fiber, neo_hookean"
        );
    }
}
