//! WGS84 latitude/longitude ↔ the local ENU frame, and azimuth rotation at the sensor (SPEC §2).
