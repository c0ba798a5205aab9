"""Stand-in for FAIRIS-Lite's fairis_lib package (lab4.fairis)."""
