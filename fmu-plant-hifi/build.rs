fn main() {
    fmu_link::build_script();
}
