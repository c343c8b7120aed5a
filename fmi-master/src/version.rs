//! The two FMI versions a binary is driven through: which function table,
//! which names.

/// The FMI version of an ABI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub const ALL: [Version; 2] = [Version::Fmi2, Version::Fmi3];

    /// The prefix of the version's function names.
    pub fn prefix(self) -> &'static str {
        match self {
            Version::Fmi2 => "fmi2",
            Version::Fmi3 => "fmi3",
        }
    }

    /// The version as the standard writes it (`fmiVersion`).
    pub fn number(self) -> &'static str {
        match self {
            Version::Fmi2 => "2.0",
            Version::Fmi3 => "3.0",
        }
    }
}
