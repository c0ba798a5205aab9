# Per-cell probabilities of a maze task, cells numbered 1..rows*cols row-major from the north-west.
Header header
string label                 # e.g. "task1", "task2/measurement", "task2/posterior"
uint32 rows
uint32 cols
float64[] probabilities      # index c-1 holds cell c
uint32[] best_cells          # every cell tied for the maximum
geometry_msgs/Point estimate # centre of the best cell (world frame, m)
geometry_msgs/Point gps      # GPS position at the same time, for comparison only
uint32[] visited             # cells visited so far (by estimate)
