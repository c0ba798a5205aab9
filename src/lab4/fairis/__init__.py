"""Run FAIRIS-Lite controllers unchanged on the package's maze simulator (`rosrun lab4 fairis`).

runner (the command), import_hook and stand_in_modules/ (what the controller's imports find),
webots (Webots' Robot and Supervisor), devices (Webots devices), generations (FAIRIS-Lite's RosBot
and HamBot), generation_choice (--robot auto), world_lookup (load_environment's file), figures
(matplotlib to PNG), session (one run's state). docs/fairis.md is the user's guide.
"""
