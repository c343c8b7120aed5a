//! No heap allocation on the doStep/get/set path of the real heli_plant model,
//! driven through the fmi2 functions this crate exports.

use fmi2_layer::master::raw::RawFmu;
use fmi2_layer::testing::alloc::CountingAlloc;

#[global_allocator]
static A: CountingAlloc = CountingAlloc;

#[test]
fn hot_path_does_not_allocate() {
    fmi2_layer::testing::assert_hot_path_does_not_allocate(RawFmu::linked(
        fmi2_layer::linked_fns!(heli_plant),
    ));
}
