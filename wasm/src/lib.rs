//! WebAssembly bindings (issue 5).
