"""Stand-in for the WebotsSim folder of FAIRIS-Lite before fairis_tools (lab4.fairis)."""
