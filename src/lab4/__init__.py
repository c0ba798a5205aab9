"""lab4: grid localization on lab4.bag and a FAIRIS maze simulator with Lab 4 task controllers."""
