//! The generated C models (generated/c with vdyn-runtime/c), linked by build.rs, behind the
//! `CModel` interface: for `vdyn bench`'s generated C row. The declarations are written by
//! build.rs from the headers' `#define`s.
#![allow(dead_code)]

include!(concat!(env!("OUT_DIR"), "/c_models.rs"));
