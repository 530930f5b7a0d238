//! Point estimators over the LOB list (SPEC §4.4).
