//! Every FMI 3.0 function of an FMU binary, loaded (`libloading`) or linked
//! in as an rlib, through the function types of the FMI 3.0 headers
//! (`fmi-sys`): the table [`Fns3`], built from the one list of the FMI 3.0
//! functions that `fmi3::export_fmu!` also emits its symbols from.
//! The safe calls over it (and over `fns2`) are in `raw`.

use crate::library::{Function, Library, ModelDescriptionFn};
use crate::sys3;

macro_rules! define_fns3 {
    ($($field:ident $symbol:ident $ty:ident $args:tt -> $ret:ty,)*) => {
        /// The FMI 3.0 entry points of one FMU binary, typed by the headers.
        #[derive(Clone, Copy)]
        pub struct Fns3 {
            $(pub $field: Function<sys3::$ty>,)*
            /// The model description symbol of `fmi3::export_fmu!`, if any.
            pub model_description: Option<ModelDescriptionFn>,
        }

        /// The name of every FMI 3.0 function.
        pub const FMI3_FUNCTIONS: &[&str] = &[$(stringify!($symbol)),*];

        impl Fns3 {
            /// Every function from the loaded `library`.
            pub fn from_library(library: &Library) -> Result<Fns3, String> {
                Ok(Fns3 {
                    $(
                        // SAFETY: the symbol of that name is the FMI 3.0
                        // function whose type the header typedef spells.
                        $field: unsafe { library.function::<Function<sys3::$ty>>(stringify!($symbol))? },
                    )*
                    // SAFETY: the symbol `fmi3::export_fmu!` emits, of this type.
                    model_description: unsafe {
                        library.function::<ModelDescriptionFn>("heli_fmi3_model_description").ok()
                    },
                })
            }
        }
    };
}
fmi3::__fmi3_functions!([define_fns3]);

/// The [`Fns3`] of an FMU crate linked into this binary as an rlib, e.g.
/// `fmi_master::linked_fns3!(heli_plant)`; each symbol is checked at
/// compile time against the header's type.
#[macro_export]
macro_rules! linked_fns3 {
    ($k:ident) => {
        $crate::fmi3::__fmi3_functions!([$crate::__linked_fns3] $k)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __linked_fns3 {
    ($k:ident $($field:ident $symbol:ident $ty:ident $args:tt -> $ret:ty,)*) => {
        $crate::fns3::Fns3 {
            $($field: $k::$symbol,)*
            model_description: Some($k::heli_fmi3_model_description),
        }
    };
}
