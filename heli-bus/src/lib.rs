//! The contract between `HeliController.fmu` and a plant FMU: the buses a
//! user wires in one step (FMI 3.0 terminals), each with its name,
//! description, members and the FMU whose outputs they are. Both FMUs take
//! their terminals from here and check their rows against it at compile
//! time ([`check`]); `build-fmu` connects the SSP's elements from it.

use fmi_core::const_str::{str_eq as same, Message};
use fmi_core::{Causality, Terminal, Variable};

/// An end of a bus: one of the two FMUs, or whatever drives the
/// controller's external reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
    /// Not an FMU of ours (a user, a reference generator).
    Outside,
}

impl Side {
    /// The FMU's role (the SSP element's name).
    pub const fn name(self) -> &'static str {
        match self {
            Side::Plant => "plant",
            Side::Controller => "controller",
            Side::Outside => "outside",
        }
    }
}

/// A bus: outputs of `from` that are inputs of `to`, member by member, the
/// same names on both ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bus {
    pub terminal: Terminal,
    /// The member variables, in table order.
    pub members: &'static [&'static str],
    pub from: Side,
    pub to: Side,
}

impl Bus {
    /// Whether `side` is an end of the bus.
    pub const fn touches(&self, side: Side) -> bool {
        same_side(self.from, side) || same_side(self.to, side)
    }
}

/// The measured state, plant to controller.
pub const MEASUREMENT: Bus = Bus {
    terminal: Terminal {
        name: "measurement",
        description: "measured state p, v, R, omega: plant outputs, controller inputs",
    },
    members: &[
        "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "R_11", "R_12", "R_13", "R_21", "R_22", "R_23",
        "R_31", "R_32", "R_33", "omega_x", "omega_y", "omega_z",
    ],
    from: Side::Plant,
    to: Side::Controller,
};

/// The rotor commands, controller to plant.
pub const ACTUATORS: Bus = Bus {
    terminal: Terminal {
        name: "actuators",
        description: "rotor commands T_m, T_t, a_s, b_s: controller outputs, plant inputs",
    },
    members: &["T_m", "T_t", "a_s", "b_s"],
    from: Side::Controller,
    to: Side::Plant,
};

/// The external reference the controller follows when `reference` = 0.
pub const REFERENCE: Bus = Bus {
    terminal: Terminal {
        name: "reference",
        description: "external reference p_ref, v_ref, a_ref (used when reference = 0)",
    },
    members: &[
        "p_ref_x", "p_ref_y", "p_ref_z", "v_ref_x", "v_ref_y", "v_ref_z", "a_ref_x", "a_ref_y",
        "a_ref_z",
    ],
    from: Side::Outside,
    to: Side::Controller,
};

/// Every bus, in the order the FMUs list their terminals.
pub const BUSES: &[Bus] = &[MEASUREMENT, ACTUATORS, REFERENCE];

/// The plant's terminals (`ModelInfo::terminals`).
pub const PLANT_TERMINALS: [Terminal; count(Side::Plant)] = terminals(Side::Plant);
/// The controller's terminals (`ModelInfo::terminals`).
pub const CONTROLLER_TERMINALS: [Terminal; count(Side::Controller)] = terminals(Side::Controller);

/// The number of buses `side` is an end of.
pub const fn count(side: Side) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < BUSES.len() {
        if BUSES[i].touches(side) {
            n += 1;
        }
        i += 1;
    }
    n
}

/// The terminals of the buses `side` is an end of, in [`BUSES`] order; `N`
/// is their [`count`].
pub const fn terminals<const N: usize>(side: Side) -> [Terminal; N] {
    let mut out = [Terminal {
        name: "",
        description: "",
    }; N];
    let (mut k, mut i) = (0, 0);
    while i < BUSES.len() {
        if BUSES[i].touches(side) {
            out[k] = BUSES[i].terminal;
            k += 1;
        }
        i += 1;
    }
    assert!(k == N, "terminals: N must be the count of the side's buses");
    out
}

/// Panics (at compile time, in a `const`) unless the table `rows` of
/// `side`'s FMU agrees with the buses: the rows of each bus's terminal are
/// its members in order, outputs where the bus leaves `side`, inputs where
/// it enters, and no row names a terminal `side` is not an end of.
/// `const _: () = heli_bus::check(VARIABLES, heli_bus::Side::Plant);`
pub const fn check(rows: &[Variable], side: Side) {
    let mut b = 0;
    while b < BUSES.len() {
        let bus = &BUSES[b];
        b += 1;
        if !bus.touches(side) {
            continue;
        }
        let causality = if same_side(bus.from, side) {
            Causality::Output
        } else {
            Causality::Input
        };
        let (mut m, mut r) = (0, 0);
        while r < rows.len() {
            let row = &rows[r];
            r += 1;
            if !same(row.terminal, bus.terminal.name) {
                continue;
            }
            if m == bus.members.len() || !same(row.name, bus.members[m]) {
                fail(row.name, bus, "is not the bus's next member");
            }
            if !same_causality(row.causality, causality) {
                fail(
                    row.name,
                    bus,
                    "has the wrong causality for the bus's direction",
                );
            }
            m += 1;
        }
        if m < bus.members.len() {
            fail(bus.members[m], bus, "has no row");
        }
    }
    let mut r = 0;
    while r < rows.len() {
        let row = &rows[r];
        r += 1;
        if row.terminal.is_empty() {
            continue;
        }
        let mut b = 0;
        while b < BUSES.len()
            && !(same(row.terminal, BUSES[b].terminal.name) && BUSES[b].touches(side))
        {
            b += 1;
        }
        if b == BUSES.len() {
            panic!(
                "{}",
                Message::new()
                    .push(row.name)
                    .push(": its terminal ")
                    .push(row.terminal)
                    .push(" is no bus of this FMU")
                    .as_str()
            );
        }
    }
}

#[track_caller]
const fn fail(name: &str, bus: &Bus, what: &str) -> ! {
    panic!(
        "{}",
        Message::new()
            .push("bus ")
            .push(bus.terminal.name)
            .push(": ")
            .push(name)
            .push(" ")
            .push(what)
            .as_str()
    )
}

const fn same_side(a: Side, b: Side) -> bool {
    a as u8 == b as u8
}

const fn same_causality(a: Causality, b: Causality) -> bool {
    a as u8 == b as u8
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::variable::Kind;

    /// A table of `side` with its ends of every bus, as the FMUs declare them.
    fn rows(side: Side) -> Vec<Variable> {
        let mut out = Vec::new();
        for bus in BUSES.iter().filter(|bus| bus.touches(side)) {
            let kind = if bus.from == side {
                Kind::Output
            } else {
                Kind::Input
            };
            for (k, member) in bus.members.iter().enumerate() {
                out.push(Variable {
                    terminal: bus.terminal.name,
                    ..Variable::declared(kind, k as u32, member, "", "a member", "", &[])
                });
            }
        }
        out
    }

    #[test]
    fn each_fmu_ends_its_buses_and_the_outside_drives_the_reference() {
        let names = |ts: &[Terminal]| ts.iter().map(|t| t.name).collect::<Vec<_>>();
        assert_eq!(names(&PLANT_TERMINALS), ["measurement", "actuators"]);
        assert_eq!(
            names(&CONTROLLER_TERMINALS),
            ["measurement", "actuators", "reference"]
        );
        check(&rows(Side::Plant), Side::Plant);
        check(&rows(Side::Controller), Side::Controller);
    }

    #[test]
    #[should_panic(expected = "bus measurement: R_21 is not the bus's next member")]
    fn members_out_of_order_are_refused() {
        let mut r = rows(Side::Plant);
        let i = r.iter().position(|v| v.name == "R_13").unwrap();
        r.swap(i, i + 1);
        check(&r, Side::Plant);
    }

    #[test]
    #[should_panic(expected = "bus actuators: T_m has the wrong causality")]
    fn a_member_with_the_wrong_direction_is_refused() {
        let mut r = rows(Side::Plant);
        let t_m = r.iter_mut().find(|v| v.name == "T_m").unwrap();
        t_m.causality = Causality::Output;
        check(&r, Side::Plant);
    }

    #[test]
    #[should_panic(expected = "bus actuators: b_s has no row")]
    fn a_missing_member_is_refused() {
        let mut r = rows(Side::Plant);
        r.retain(|v| v.name != "b_s");
        check(&r, Side::Plant);
    }

    #[test]
    #[should_panic(expected = "p_ref_x: its terminal reference is no bus of this FMU")]
    fn a_terminal_of_another_fmu_is_refused() {
        let mut r = rows(Side::Plant);
        r.extend(
            rows(Side::Controller)
                .into_iter()
                .filter(|v| v.terminal == "reference"),
        );
        check(&r, Side::Plant);
    }
}
