//! Every FMI 2.0 function of an FMU binary, loaded (`libloading`) or linked
//! in as an rlib, through the function types of the FMI 2.0 headers
//! (`fmi-sys`): the table [`Fns2`], built from the one list of the FMI 2.0
//! functions that `fmi2::export_fmu!` also emits its symbols from.
//! The safe calls over it (and over `fns3`) are in `raw`.

use crate::library::{Function, Library, ModelDescriptionFn};
use crate::sys2;

macro_rules! define_fns {
    ($($field:ident $symbol:ident $ty:ident $args:tt -> $ret:ty,)*) => {
        /// The entry points of one FMU binary, typed by the FMI 2.0 headers.
        #[derive(Clone, Copy)]
        pub struct Fns2 {
            $(pub $field: Function<sys2::$ty>,)*
            /// The model description symbol of `fmi2::export_fmu!`, if the
            /// binary has one (a master needs only the fmi2 functions).
            pub model_description: Option<ModelDescriptionFn>,
        }

        /// The name of every FMI 2.0 function.
        pub const FMI2_FUNCTIONS: &[&str] = &[$(stringify!($symbol)),*];

        impl Fns2 {
            /// Every function from the loaded `library`.
            pub fn from_library(library: &Library) -> Result<Fns2, String> {
                Ok(Fns2 {
                    $(
                        // SAFETY: the symbol of that name is the FMI 2.0
                        // function whose type the header typedef spells.
                        $field: unsafe { library.function::<Function<sys2::$ty>>(stringify!($symbol))? },
                    )*
                    // SAFETY: the symbol `fmi2::export_fmu!` emits, of this type.
                    model_description: unsafe {
                        library.function::<ModelDescriptionFn>("heli_fmi2_model_description").ok()
                    },
                })
            }
        }
    };
}
fmi2::__fmi2_functions!([define_fns]);

/// The [`Fns2`] of an FMU crate linked into this binary as an rlib, e.g.
/// `fmi_master::linked_fns2!(heli_plant)`; each symbol is checked at compile
/// time against the header's type. Link at most one FMU crate per binary:
/// they all export the same C symbols.
#[macro_export]
macro_rules! linked_fns2 {
    ($k:ident) => {
        $crate::fmi2::__fmi2_functions!([$crate::__linked_fns2] $k)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __linked_fns2 {
    ($k:ident $($field:ident $symbol:ident $ty:ident $args:tt -> $ret:ty,)*) => {
        $crate::fns2::Fns2 {
            $($field: $k::$symbol,)*
            model_description: Some($k::heli_fmi2_model_description),
        }
    };
}
