# The grid filter's estimate after one step.
Header header
string step              # "motion" or "measurement"
uint32 step_index        # 1 for the first step
int32 i                  # most likely cell, 1-based indices (x, y, heading); 0 0 0: none (uniform belief)
int32 j
int32 k
float64 x                # metric pose of the estimate (m, m, rad), world frame (uniform: its mean)
float64 y
float64 theta
float64 probability      # probability mass of the most likely cell
