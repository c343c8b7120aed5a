//! Variables: the row type of an FMU's table and [`crate::variables!`], the
//! declaration form that writes each variable once, where its data lives.
//!
//! Nothing here depends on the FMI version: the FMI 2.0 and 3.0 writers and
//! ABIs read the same rows.

/// A value reference (the same 32-bit unsigned integer in FMI 2.0 and 3.0).
pub type ValueReference = u32;

/// The base type of a variable (FMI 2.0 `Real`/`Integer`, FMI 3.0
/// `Float64`/`Int32`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// How a known enters an unknown (FMI `dependenciesKind`): with no
/// particular structure, or linearly with a factor that is a constant or a
/// fixed parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DependencyKind {
    /// f(v): no particular structure (the standard's default).
    Dependent,
    /// c v with c a constant.
    Constant,
    /// p v with p a function of fixed parameters only.
    Fixed,
}

impl DependencyKind {
    /// The attribute value of the model description (FMI 2.0 and 3.0).
    pub const fn as_str(self) -> &'static str {
        match self {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
            DependencyKind::Fixed => "fixed",
        }
    }
}

/// What a declared row is; [`crate::variables!`] takes it from the group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A fixed parameter with an exact start.
    Parameter,
    /// A continuous input.
    Input,
    /// A continuous output computed by the model (initial calculated).
    Output,
    /// A continuous local computed by the model (initial calculated).
    Local,
    /// The derivative of a continuous state.
    Derivative,
}

/// One row of an FMU's table: name, value reference, type, causality,
/// variability, unit and description of a variable, its dependency group
/// (if it is a known) and what it depends on (if it is an unknown).
///
/// Start values are not rows' data: they are the model's own defaults,
/// read from a fresh model (see `table::start`), so the XML, the GUID and
/// the FMU's initial values cannot disagree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub value_reference: ValueReference,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` writes no `initial` attribute (the standard's default applies).
    pub initial: Option<Initial>,
    /// Unit name from the unit catalogue (`crate::units`), if any.
    pub unit: Option<&'static str>,
    pub description: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The dependency group of a known (input, state): what
    /// [`Variable::depends_on`] entries name. Empty if none.
    pub group: &'static str,
    /// For a derivative `der(x)`: the name of `x`. The order of the
    /// derivative rows in the table is the order of the continuous states.
    pub derivative_of: Option<&'static str>,
    /// For an output or a derivative: the knowns it depends on, each entry a
    /// dependency group or a variable name, resolved in table order (entries
    /// in the order given). An output that is a continuous state depends on
    /// itself, which needs no entry.
    pub depends_on: &'static [&'static str],
    /// The kinds of the dependencies that are not
    /// [`DependencyKind::Dependent`], each entry a dependency group or a
    /// variable name of [`Variable::depends_on`] with its kind. An output
    /// that is a continuous state depends on itself with the kind
    /// [`DependencyKind::Constant`], which needs no entry.
    pub dependency_kinds: &'static [(&'static str, DependencyKind)],
    /// For an initial unknown: the knowns of Initialization Mode its value
    /// there depends on (inputs, parameters and other variables with
    /// initial exact, the independent variable), each entry a dependency
    /// group or a variable name as in [`Variable::depends_on`]. `None` is
    /// not declared: it depends on every known (the standard's default).
    pub initial_depends_on: Option<&'static [&'static str]>,
    /// The terminal (a bus a user connects in one step, FMI 3.0
    /// terminalsAndIcons.xml) this variable is a member of; empty if none.
    pub terminal: &'static str,
}

impl Variable {
    /// A row with every optional field empty; build tables with struct update
    /// syntax: `Variable { name: .., ..Variable::EMPTY }`.
    pub const EMPTY: Variable = Variable {
        name: "",
        value_reference: 0,
        var_type: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: None,
        unit: None,
        description: "",
        min: None,
        max: None,
        group: "",
        derivative_of: None,
        depends_on: &[],
        dependency_kinds: &[],
        initial_depends_on: None,
        terminal: "",
    };

    /// A declared Real row (what [`crate::variables!`] expands to). `unit` ""
    /// is no unit.
    pub const fn declared(
        kind: Kind,
        value_reference: ValueReference,
        name: &'static str,
        unit: &'static str,
        description: &'static str,
        group: &'static str,
        depends_on: &'static [&'static str],
    ) -> Variable {
        let (causality, variability, initial) = match kind {
            Kind::Parameter => (
                Causality::Parameter,
                Variability::Fixed,
                Some(Initial::Exact),
            ),
            Kind::Input => (Causality::Input, Variability::Continuous, None),
            Kind::Output => (
                Causality::Output,
                Variability::Continuous,
                Some(Initial::Calculated),
            ),
            Kind::Local | Kind::Derivative => (
                Causality::Local,
                Variability::Continuous,
                Some(Initial::Calculated),
            ),
        };
        Variable {
            name,
            value_reference,
            causality,
            variability,
            initial,
            unit: if unit.is_empty() { None } else { Some(unit) },
            description,
            group,
            depends_on,
            ..Variable::EMPTY
        }
    }

    /// A declared fixed Integer parameter in `[min, max]`.
    pub const fn integer_parameter(
        value_reference: ValueReference,
        name: &'static str,
        min: i32,
        max: i32,
        description: &'static str,
    ) -> Variable {
        Variable {
            var_type: VarType::Integer,
            min: Some(min as f64),
            max: Some(max as f64),
            ..Variable::declared(
                Kind::Parameter,
                value_reference,
                name,
                "",
                description,
                "",
                &[],
            )
        }
    }

    /// A declared derivative `der(of)`.
    pub const fn derivative(
        value_reference: ValueReference,
        name: &'static str,
        of: &'static str,
        unit: &'static str,
        description: &'static str,
        depends_on: &'static [&'static str],
    ) -> Variable {
        Variable {
            derivative_of: Some(of),
            ..Variable::declared(
                Kind::Derivative,
                value_reference,
                name,
                unit,
                description,
                "",
                depends_on,
            )
        }
    }

    /// The `initial` that applies when the row gives none (FMI 2.0 section
    /// 2.2.7, FMI 3.0 section 2.4.7.5); `None` for inputs and the
    /// independent variable, which have no `initial`.
    pub const fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match self.causality {
            Causality::Parameter => Some(Initial::Exact),
            Causality::CalculatedParameter => Some(Initial::Calculated),
            Causality::Input | Causality::Independent => None,
            Causality::Output | Causality::Local => match self.variability {
                Variability::Constant => Some(Initial::Exact),
                _ => Some(Initial::Calculated),
            },
        }
    }

    /// Whether the variable has a start value (written to the XML, and the
    /// model's own initial value): everything but the independent variable
    /// and what is calculated.
    pub const fn has_start(&self) -> bool {
        !matches!(self.causality, Causality::Independent)
            && !matches!(self.effective_initial(), Some(Initial::Calculated))
    }
}

/// The rows of `parts` one after the other, at compile time; `N` must be
/// their total length (use [`crate::table!`], which computes it).
pub const fn concat_rows<const N: usize>(parts: &[&[Variable]]) -> [Variable; N] {
    let mut out = [Variable::EMPTY; N];
    let (mut k, mut i) = (0, 0);
    while i < parts.len() {
        let mut j = 0;
        while j < parts[i].len() {
            out[k] = parts[i][j];
            k += 1;
            j += 1;
        }
        i += 1;
    }
    assert!(k == N, "concat_rows: N must be the total number of rows");
    out
}

/// The total number of rows of `parts`.
pub const fn total_rows(parts: &[&[Variable]]) -> usize {
    let (mut n, mut i) = (0, 0);
    while i < parts.len() {
        n += parts[i].len();
        i += 1;
    }
    n
}

/// The first two rows `(i, j)`, `i < j`, of `rows` with one value reference.
pub const fn value_reference_collision(rows: &[Variable]) -> Option<(usize, usize)> {
    let mut j = 1;
    while j < rows.len() {
        let mut i = 0;
        while i < j {
            if rows[i].value_reference == rows[j].value_reference {
                return Some((i, j));
            }
            i += 1;
        }
        j += 1;
    }
    None
}

/// Panics (at compile time, in a `const`) if two rows of `rows` share a
/// value reference, naming both.
pub const fn check_value_references(rows: &[Variable]) {
    if let Some((i, j)) = value_reference_collision(rows) {
        let message = crate::const_str::Message::new()
            .push("value reference ")
            .number(rows[i].value_reference)
            .push(" is given to both ")
            .push(rows[i].name)
            .push(" and ")
            .push(rows[j].name);
        panic!("{}", message.as_str());
    }
}

/// An FMU's table from declared groups, in order, as a `[Variable; N]`:
/// `pub const VARIABLES: &[Variable] = &table![parameters::ROWS, inputs::ROWS];`
/// Two rows with one value reference do not compile
/// ([`check_value_references`]).
#[macro_export]
macro_rules! table {
    ($($part:expr),+ $(,)?) => {{
        const PARTS: &[&[$crate::Variable]] = &[$(&$part),+];
        const ROWS: [$crate::Variable; $crate::variable::total_rows(PARTS)] =
            $crate::variable::concat_rows(PARTS);
        const _: () = $crate::variable::check_value_references(&ROWS);
        ROWS
    }};
}

/// Declares groups of variables, each variable once: its value reference,
/// name, unit, description, dependency group or dependencies, and the place
/// (field or expression) it reads or writes. Each group becomes a module
/// with
///
/// - `ROWS`: the group's [`Variable`] rows, in declaration order;
/// - `get(owner.., vr) -> Option<f64>`: the Real variable `vr` (one `match`,
///   compiled to a jump table over dense value references);
/// - `contains(vr)`: whether `vr` is one of the group's Real variables;
/// - for `parameter` and `input` groups also `slot(&mut owner, vr)` (where
///   a set writes) and `set(&mut owner, vr, value)` (the store in each arm),
///   for Integer rows `get_integer`/`set_integer`, and the Real variables
///   as an array in row order: `COUNT`, `index(vr)` (a variable's position),
///   `values(&owner)` and `set_values(&mut owner, &values)` (an owner that
///   is set every step can keep its inputs as such an array, where a set
///   is one store, and read them as the owner's fields).
///
/// The group's kind (`parameter`, `input`, `output`, `local`, `derivative`)
/// gives causality, variability and initial. A computed group (not
/// `parameter` or `input`) may take a scalar type parameter,
/// `output<T: Bound>(y: &State<T>)`: its `get` is then generic and returns a
/// `T`, so the rows that give f64 values also give their derivatives when
/// `T` is a dual number. Rows:
///
/// ```text
/// VR "name" "unit" "description" [in "group"] [bus "terminal"] [deps(EXPR)] [kinds(EXPR)] [init(EXPR)] => PLACE;   Real
/// VR "name" int(MIN, MAX) "description" => STORED_TYPE: PLACE;          Integer parameter
/// VR der("state") "unit" deps(EXPR) [kinds(EXPR)] => PLACE;             derivative of a state
/// ```
///
/// `in "group"` tags a known (input or state) for the `deps(...)` of
/// unknowns; `bus "terminal"` makes the variable a member of that terminal
/// (see [`crate::model::Terminal`]); `deps` is a `&[&str]` of group or
/// variable names (see [`Variable::depends_on`]); `kinds` is a
/// `&[(&str, DependencyKind)]` of those that enter linearly (see
/// [`Variable::dependency_kinds`]); `init` likewise names
/// what an initial unknown depends on in Initialization Mode (see
/// [`Variable::initial_depends_on`]; without it, every known). The unit
/// `""` is none. A `parameter` or `input` group has one owner argument
/// `name: Type` (read as `&Type`, written as `&mut Type`); other groups
/// take the arguments as written.
/// Start values are read from the owner's defaults through `get`.
#[macro_export]
macro_rules! variables {
    () => {};
    (
        $(#[$meta:meta])*
        $vis:vis mod $group:ident : $kind:ident $(< $scalar:ident : $bound:path >)?
            ( $($arg:ident : $argty:ty),* $(,)? ) {
            $($body:tt)*
        }
        $($rest:tt)*
    ) => {
        $crate::variables!(@rows
            [$(#[$meta])* $vis $group $kind [$($scalar : $bound)?] ($($arg : $argty),*)]
            [] [] []
            $($body)*
        );
        $crate::variables!($($rest)*);
    };

    // An Integer parameter.
    (@rows $hdr:tt [$($row:tt)*] [$($real:tt)*] [$($int:tt)*]
        $vr:literal $name:literal int($min:expr, $max:expr) $desc:literal
        => $stored:ty : $place:expr ; $($rest:tt)*
    ) => {
        $crate::variables!(@rows $hdr
            [$($row)* (int $vr $name $min, $max, $desc)]
            [$($real)*]
            [$($int)* ($vr $stored, $place)]
            $($rest)*);
    };
    // The derivative of a state.
    (@rows $hdr:tt [$($row:tt)*] [$($real:tt)*] [$($int:tt)*]
        $vr:literal der($of:literal) $unit:literal deps($deps:expr) $(kinds($kinds:expr))?
        => $place:expr ; $($rest:tt)*
    ) => {
        $crate::variables!(@rows $hdr
            [$($row)* (der $vr $of $unit, $deps, [$($kinds)?])]
            [$($real)* ($vr $place)]
            [$($int)*]
            $($rest)*);
    };
    // A Real variable.
    (@rows $hdr:tt [$($row:tt)*] [$($real:tt)*] [$($int:tt)*]
        $vr:literal $name:literal $unit:literal $desc:literal
        $(in $dgroup:literal)? $(bus $bus:literal)? $(deps($deps:expr))? $(kinds($kinds:expr))?
        $(init($init:expr))?
        => $place:expr ; $($rest:tt)*
    ) => {
        $crate::variables!(@rows $hdr
            [$($row)* (real $vr $name $unit $desc [$($dgroup)?] [$($bus)?] [$($deps)?] [$($kinds)?] [$($init)?])]
            [$($real)* ($vr $place)]
            [$($int)*]
            $($rest)*);
    };
    // Every row read: the module.
    (@rows [$(#[$meta:meta])* $vis:vis $group:ident $kind:ident $scalar:tt ($($arg:ident : $argty:ty),*)]
        [$($row:tt)*] [$(($rvr:literal $rplace:expr))*] [$($int:tt)*]
    ) => {
        $(#[$meta])*
        $vis mod $group {
            #[allow(unused_imports)]
            use super::*;

            /// The group's rows, in declaration order.
            pub const ROWS: [$crate::Variable; $crate::variables!(@count $($row)*)] =
                [$($crate::variables!(@variable $kind $row)),*];

            /// Whether `vr` is one of the group's Real variables.
            #[inline(always)]
            #[allow(dead_code)]
            pub const fn contains(vr: $crate::ValueReference) -> bool {
                match vr {
                    $($rvr => true,)*
                    _ => false,
                }
            }

            $crate::variables!(@fns $kind $scalar ($($arg : $argty),*) [$(($rvr $rplace))*] [$($int)*]);
        }
    };

    // `match vr` from each Real row's value reference to its position.
    (@index $vr:ident [$($arm:tt)*] [$($one:tt)*] $first:literal $($rest:literal)*) => {
        $crate::variables!(@index $vr [$($arm)* $first => Some(0 $($one)*),] [$($one)* + 1] $($rest)*)
    };
    (@index $vr:ident [$($arm:tt)*] [$($one:tt)*]) => {
        match $vr {
            $($arm)*
            _ => None,
        }
    };

    (@count $($row:tt)*) => { <[()]>::len(&[$($crate::variables!(@one $row)),*]) };
    (@one $row:tt) => { () };

    (@variable $kind:ident (int $vr:literal $name:literal $min:expr, $max:expr, $desc:literal)) => {
        $crate::Variable::integer_parameter($vr, $name, $min, $max, $desc)
    };
    (@variable $kind:ident (der $vr:literal $of:literal $unit:literal, $deps:expr, [$($kinds:expr)?])) => {
        $crate::Variable {
            dependency_kinds: $crate::variables!(@deps $($kinds)?),
            ..$crate::Variable::derivative(
                $vr,
                concat!("der(", $of, ")"),
                $of,
                $unit,
                concat!("derivative of ", $of),
                $deps,
            )
        }
    };
    (@variable $kind:ident
        (real $vr:literal $name:literal $unit:literal $desc:literal [$($dgroup:literal)?] [$($bus:literal)?] [$($deps:expr)?] [$($kinds:expr)?] [$($init:expr)?])
    ) => {
        $crate::Variable {
            terminal: $crate::variables!(@group $($bus)?),
            dependency_kinds: $crate::variables!(@deps $($kinds)?),
            initial_depends_on: $crate::variables!(@init $($init)?),
            ..$crate::Variable::declared(
                $crate::variables!(@kind $kind),
                $vr,
                $name,
                $unit,
                $desc,
                $crate::variables!(@group $($dgroup)?),
                $crate::variables!(@deps $($deps)?),
            )
        }
    };
    (@group) => { "" };
    (@group $dgroup:literal) => { $dgroup };
    (@deps) => { &[] };
    (@deps $deps:expr) => { $deps };
    (@init) => { None };
    (@init $init:expr) => { Some($init) };

    (@kind parameter) => { $crate::variable::Kind::Parameter };
    (@kind input) => { $crate::variable::Kind::Input };
    (@kind output) => { $crate::variable::Kind::Output };
    (@kind local) => { $crate::variable::Kind::Local };
    (@kind derivative) => { $crate::variable::Kind::Derivative };

    // Settable groups: one owner, read by reference, written through `slot`.
    // (Inputs are set every step: their look-ups inline into the set loop.)
    (@fns parameter [] $args:tt $reals:tt $ints:tt) => {
        $crate::variables!(@settable [inline] $args $reals $ints);
    };
    (@fns input [] $args:tt $reals:tt $ints:tt) => {
        $crate::variables!(@settable [inline(always)] $args $reals $ints);
    };
    (@fns $kind:ident [] ($($arg:ident : $argty:ty),*) [$(($rvr:literal $rplace:expr))*] []) => {
        /// The Real variable `vr` of this group.
        #[inline(always)]
        #[allow(unused_variables, unreachable_code)]
        pub fn get($($arg: $argty,)* vr: $crate::ValueReference) -> Option<f64> {
            Some(match vr {
                $($rvr => $rplace,)*
                _ => return None,
            })
        }
    };
    // A computed group over a scalar type parameter: the same rows evaluate
    // in `f64` or, for exact derivatives, in a dual number.
    (@fns $kind:ident [$scalar:ident : $bound:path] ($($arg:ident : $argty:ty),*) [$(($rvr:literal $rplace:expr))*] []) => {
        /// The Real variable `vr` of this group.
        #[inline(always)]
        #[allow(unused_variables, unreachable_code)]
        pub fn get<$scalar: $bound>($($arg: $argty,)* vr: $crate::ValueReference) -> Option<$scalar> {
            Some(match vr {
                $($rvr => $rplace,)*
                _ => return None,
            })
        }
    };
    (@settable [$inline:meta] ($owner:ident : $ty:ty) [$(($rvr:literal $rplace:expr))*] [$(($ivr:literal $ity:ty, $iplace:expr))*]) => {
        /// The Real variable `vr` of this group.
        #[$inline]
        #[allow(dead_code, unreachable_code)]
        pub fn get($owner: &$ty, vr: $crate::ValueReference) -> Option<f64> {
            Some(match vr {
                $($rvr => $rplace,)*
                _ => return None,
            })
        }

        /// Where a set of the Real variable `vr` writes.
        #[$inline]
        #[allow(dead_code, unreachable_code)]
        pub fn slot($owner: &mut $ty, vr: $crate::ValueReference) -> Option<&mut f64> {
            Some(match vr {
                $($rvr => &mut $rplace,)*
                _ => return None,
            })
        }

        /// The number of Real variables of this group.
        #[allow(dead_code)]
        pub const COUNT: usize = $crate::variables!(@count $(($rvr))*);

        /// The position of the Real variable `vr` among the group's Real
        /// rows (a subtraction over dense value references): where
        /// [`values`] puts it.
        #[$inline]
        #[allow(dead_code)]
        pub const fn index(vr: $crate::ValueReference) -> Option<usize> {
            $crate::variables!(@index vr [] [] $($rvr)*)
        }

        /// The group's Real variables in `owner`, in row order.
        #[allow(dead_code)]
        pub fn values($owner: &$ty) -> [f64; COUNT] {
            [$($rplace),*]
        }

        /// Set the group's Real variables in `owner` to `values`, in row
        /// order: one store each, no look-up.
        #[inline]
        #[allow(dead_code, unused_assignments)]
        pub fn set_values($owner: &mut $ty, values: &[f64; COUNT]) {
            let mut k = 0;
            $(
                $rplace = values[k];
                k += 1;
            )*
        }

        /// Set the Real variable `vr` of this group to `value`; false if
        /// `vr` is not one. (The store in each arm keeps its address a
        /// constant offset, where a returned `slot` is a computed pointer.)
        #[$inline]
        #[allow(dead_code, unreachable_code)]
        pub fn set($owner: &mut $ty, vr: $crate::ValueReference, value: f64) -> bool {
            match vr {
                $($rvr => $rplace = value,)*
                _ => return false,
            }
            true
        }

        /// The Integer variable `vr` of this group.
        #[allow(dead_code, unused_variables, clippy::unnecessary_cast)]
        pub fn get_integer($owner: &$ty, vr: $crate::ValueReference) -> Option<i32> {
            match vr {
                $($ivr => Some($iplace as i32),)*
                _ => None,
            }
        }

        /// Set the Integer variable `vr` of this group (the layer has checked
        /// its range); `None` if `vr` is not one.
        #[allow(dead_code, unused_variables, unreachable_code, clippy::unnecessary_cast)]
        pub fn set_integer($owner: &mut $ty, vr: $crate::ValueReference, value: i32) -> Option<()> {
            match vr {
                $($ivr => $iplace = value as $ity,)*
                _ => return None,
            }
            Some(())
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(value_reference: ValueReference, name: &'static str) -> Variable {
        Variable {
            name,
            value_reference,
            ..Variable::EMPTY
        }
    }

    #[test]
    fn the_first_collision_is_found_and_named() {
        let rows = [
            row(1, "a"),
            row(2, "b"),
            row(3, "c"),
            row(2, "d"),
            row(1, "e"),
        ];
        assert_eq!(value_reference_collision(&rows), Some((1, 3)));
        assert_eq!(value_reference_collision(&rows[..3]), None);
        let e = std::panic::catch_unwind(|| check_value_references(&rows)).unwrap_err();
        let message = e.downcast_ref::<String>().unwrap();
        assert_eq!(message, "value reference 2 is given to both b and d");
    }
}
