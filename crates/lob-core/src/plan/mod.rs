//! The planner: the agent's next heading (SPEC §5).
