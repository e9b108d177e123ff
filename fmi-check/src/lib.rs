#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
// Both modules are hosts, the other side of the FFI boundary: they call the exported C
// functions with raw pointers, a SAFETY line at each block. Nothing else is unsafe.
#![deny(unsafe_code)]

#[allow(unsafe_code)]
pub mod harness;
#[allow(unsafe_code)]
pub mod hostile;

#[cfg(test)]
#[allow(unsafe_code)] // the C-API tests call the exports as a host
mod tests;

// The tests count allocations (harness::alloc).
#[cfg(test)]
#[global_allocator]
static ALLOCATOR: harness::alloc::Counting = harness::alloc::Counting;
