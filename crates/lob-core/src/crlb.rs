//! Fisher information and the Cramér–Rao lower bound for bearings-only localization (SPEC §4.5).
