//! Ellipses from the feasible region and from estimates (SPEC §4.1–§4.3, §4.6).
