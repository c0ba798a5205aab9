"""Stand-in for FAIRIS-Lite's fairis_tools package (lab4.fairis)."""
