# The rubric of rosrun lab4 grade: the items of the CDA 4621 Lab 4 handout a run can measure, and
# their points (docs/grading.md#the-rubric-gradescsv). A run earns an item's points times the share
# of it the run shows; a submission gets the mean over its runs.
#
# THE ITEM POINTS BELOW ARE PLACEHOLDERS: the handout's point values were not available when this
# file was written. Only the collision rule (-5 each, at most -5) is the handout's, as issue 23
# quotes it. Before grading for real, set the points to your term's handout and delete the
# `placeholder` line (or give --rubric FILE with the same keys and no `placeholder`); while it is
# true, the grader's first lines, index.html and grades.csv's note say the totals are placeholders.
placeholder: true
task1:
  probabilities: 10     # the cells' probabilities printed in each cell entered (share of the entries)
  estimate: 10          # the most likely cell printed in each cell entered (share of the entries)
  estimate_correct: 10  # ... and it was the GPS cell (share of the entries)
  coverage: 20          # every cell reachable from the start visited
task2:
  probabilities: 10     # the cells' probabilities printed in each cell entered (share of the entries)
  estimate: 10          # the predicted cell(s) printed in each cell entered (share of the entries)
  distinct_cells: 20    # at least 15 different cells (or all reachable), revisits only out of dead ends
collision_points: -5    # per collision in a run
collision_cap: -5       # the most one run loses to collisions
