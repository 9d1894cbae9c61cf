//! FMI 2.0 co-simulation FMUs (issue 3).
