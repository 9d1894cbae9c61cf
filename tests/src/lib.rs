//! Cross-crate tests live in tests/tests/*.rs and the language folders beside them.
