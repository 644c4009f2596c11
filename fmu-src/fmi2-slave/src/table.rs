//! Variable tables without hand numbering: [`variable_table!`](crate::variable_table) numbers the
//! variables of one list per base type in list order and defines a typed accessor ([`Var`]) for each.

use std::marker::PhantomData;

use crate::model::Values;
use crate::variables::{BaseType, SimpleType, Variable};

/// A Real variable for a `variable_table!` list (numbered by the macro).
pub const fn real(name: &'static str) -> Variable {
    Variable::real(name, 0)
}
/// A fixed Real parameter with its description, unit and start value, for a `variable_table!`
/// list (further attributes, e.g. `.min_real`, chain on).
pub const fn fixed_real(
    name: &'static str,
    description: &'static str,
    unit: &'static str,
    start: f64,
) -> Variable {
    real(name)
        .describe(description)
        .fixed_parameter()
        .unit(unit)
        .start_real(start)
}
/// An Integer variable for a `variable_table!` list.
pub const fn integer(name: &'static str) -> Variable {
    Variable::integer(name, 0)
}
/// A Boolean variable for a `variable_table!` list.
pub const fn boolean(name: &'static str) -> Variable {
    Variable::boolean(name, 0)
}
/// A String variable for a `variable_table!` list.
pub const fn string(name: &'static str) -> Variable {
    Variable::string(name, 0)
}
/// An Enumeration variable of type `ty` for a `variable_table!` list (Integer storage).
pub const fn enumeration(name: &'static str, ty: &'static SimpleType) -> Variable {
    Variable::enumeration(name, 0, ty)
}

/// The variables with value references `0..n` per base type, in list order.
pub const fn numbered<const N: usize>(mut vars: [Variable; N]) -> [Variable; N] {
    let mut next = [0u32; 4];
    let mut i = 0;
    while i < N {
        let t = vars[i].base_type() as usize;
        vars[i].vr = next[t];
        next[t] += 1;
        i += 1;
    }
    vars
}

/// The Rust type a base type is stored as in [`Values`].
pub trait Stored {
    const TYPE: BaseType;
    fn slot(v: &Values) -> &[Self]
    where
        Self: Sized;
    fn slot_mut(v: &mut Values) -> &mut [Self]
    where
        Self: Sized;
}

impl Stored for f64 {
    const TYPE: BaseType = BaseType::Real;
    fn slot(v: &Values) -> &[f64] {
        &v.real
    }
    fn slot_mut(v: &mut Values) -> &mut [f64] {
        &mut v.real
    }
}

impl Stored for i32 {
    const TYPE: BaseType = BaseType::Integer;
    fn slot(v: &Values) -> &[i32] {
        &v.integer
    }
    fn slot_mut(v: &mut Values) -> &mut [i32] {
        &mut v.integer
    }
}

impl Stored for bool {
    const TYPE: BaseType = BaseType::Boolean;
    fn slot(v: &Values) -> &[bool] {
        &v.boolean
    }
    fn slot_mut(v: &mut Values) -> &mut [bool] {
        &mut v.boolean
    }
}

impl Stored for String {
    const TYPE: BaseType = BaseType::String;
    fn slot(v: &Values) -> &[String] {
        &v.string
    }
    fn slot_mut(v: &mut Values) -> &mut [String] {
        &mut v.string
    }
}

/// A typed handle on one variable of a table: its value reference and how to read and write it.
pub struct Var<T> {
    vr: u32,
    stored: PhantomData<fn() -> T>,
}

impl<T> Clone for Var<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Var<T> {}

impl<T: Stored> Var<T> {
    /// The handle of `v`; a compile-time error (in a `const`) when `T` is not its storage type.
    pub const fn of(v: &Variable) -> Self {
        assert!(
            v.base_type() as usize == T::TYPE as usize,
            "the Rust type of a variable_table! entry does not match its variable"
        );
        Var {
            vr: v.vr,
            stored: PhantomData,
        }
    }

    pub const fn vr(self) -> u32 {
        self.vr
    }

    /// The index into its type's storage in [`Values`].
    pub const fn index(self) -> usize {
        self.vr as usize
    }
}

/// The storage types read and written by value (all but `String`).
pub trait Copied: Stored + Copy {}
impl Copied for f64 {}
impl Copied for i32 {}
impl Copied for bool {}

impl<T: Copied> Var<T> {
    pub fn get(self, v: &Values) -> T {
        T::slot(v)[self.index()]
    }
    pub fn set(self, v: &mut Values, x: T) {
        T::slot_mut(v)[self.index()] = x;
    }
}

impl Var<String> {
    pub fn get(self, v: &Values) -> &str {
        &v.string[self.index()]
    }
    pub fn set(self, v: &mut Values, x: impl Into<String>) {
        v.string[self.index()] = x.into();
    }
}

/// One list per FMU → the variable table (value references numbered per base type in list order),
/// a typed [`Var`] constant per entry, and the table's length, all in module `$module`.
///
/// Each entry is `NAME: RustType = variable`, the variable built from [`real`], [`integer`],
/// [`boolean`], [`string`] or [`enumeration`] and the usual [`Variable`] builder methods; the
/// Rust type is the storage type (`f64`, `i32` also for enumerations, `bool`, `String`) and is
/// checked at compile time. The module sees the items of the module that invokes the macro.
///
/// ```
/// use fmi2_slave::{Values, Variable, ModelInfo, DefaultExperiment};
///
/// fmi2_slave::variable_table! {
///     /// The lag's variables.
///     mod vr, static VARIABLES;
///     U: f64 = real("u").describe("input").input().start_real(0.0),
///     Y: f64 = real("y").describe("output").output(&["u"]),
///     ON: bool = boolean("on").describe("switch").fixed_parameter().start_boolean(true),
///     T: f64 = real("T").describe("time constant").fixed_parameter().start_real(1.0),
/// }
///
/// assert_eq!((vr::U.vr(), vr::Y.vr(), vr::T.vr(), vr::ON.vr()), (0, 1, 2, 0));
/// assert_eq!(VARIABLES.len(), vr::COUNT);
/// # static INFO: ModelInfo = ModelInfo { identifier: "Lag", description: "lag", version: "1",
/// #     variables: &VARIABLES, units: &[], documentation_html: "", resources: &[],
/// #     default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None } };
/// let mut v = Values::start(&INFO);
/// let u = vr::U.get(&v);
/// vr::Y.set(&mut v, 2.0 * u);
/// assert!(vr::ON.get(&v) && vr::T.get(&v) == 1.0);
/// ```
///
/// A Rust type that is not the variable's storage type does not compile:
///
/// ```compile_fail
/// fmi2_slave::variable_table! {
///     mod vr, static VARIABLES;
///     U: bool = real("u").describe("input").input().start_real(0.0),
/// }
/// const _: u32 = vr::U.vr();
/// ```
#[macro_export]
macro_rules! variable_table {
    (
        $(#[$meta:meta])*
        $vis:vis mod $module:ident, static $table:ident;
        $( $name:ident : $ty:ty = $var:expr ),+ $(,)?
    ) => {
        $(#[$meta])*
        $vis mod $module {
            #[allow(unused_imports)]
            use super::*;
            #[allow(unused_imports)]
            use $crate::table::{boolean, enumeration, integer, real, string};

            #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
            enum Position {
                $($name),+
            }

            /// The number of variables.
            pub const COUNT: usize = [$(stringify!($name)),+].len();

            /// The variables, numbered.
            pub const TABLE: [$crate::Variable; COUNT] = $crate::table::numbered([$($var),+]);

            $(
                pub const $name: $crate::table::Var<$ty> =
                    $crate::table::Var::of(&TABLE[Position::$name as usize]);
            )+
        }

        static $table: [$crate::Variable; $module::COUNT] = $module::TABLE;
    };
}
