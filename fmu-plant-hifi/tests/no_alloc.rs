//! No heap allocation on the doStep/get/set path of the real heli_plant_hifi model,
//! driven through the fmi2 and the fmi3 functions this crate exports.

use fmi_master::alloc::CountingAlloc;
use fmi_master::raw::RawFmu;

#[global_allocator]
static A: CountingAlloc = CountingAlloc;

#[test]
fn hot_path_does_not_allocate() {
    fmi_master::testkit::assert_hot_path_does_not_allocate(RawFmu::linked2(
        fmi_master::linked_fns2!(heli_plant_hifi),
    ));
    fmi_master::testkit::assert_hot_path_does_not_allocate(RawFmu::linked3(
        fmi_master::linked_fns3!(heli_plant_hifi),
    ));
}
