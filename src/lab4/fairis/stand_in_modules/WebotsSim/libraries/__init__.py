"""Stand-in for WebotsSim/libraries."""
