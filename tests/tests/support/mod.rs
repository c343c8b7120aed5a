//! What the tests of the built FMUs share (each test binary declares
//! `mod support;`): their binaries through the C ABIs (`abi`, with every
//! FMI function's call in `abi::calls`), the `fmi` crate's importers
//! (`importer`), and another platform's binaries under its emulator
//! (`cross`).

#![allow(dead_code)]

pub mod abi;
pub mod cross;
pub mod importer;
