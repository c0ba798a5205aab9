"""Stand-in modules for FAIRIS controllers (README.md). Served by lab4.fairis.import_hook under their
top-level names to the controller of a run only; listed here as lab4 subpackages so they install."""
