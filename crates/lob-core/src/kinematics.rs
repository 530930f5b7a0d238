//! Vehicle kinematics: constant speed, bounded turn rate, chord or arc motion (SPEC §5).
