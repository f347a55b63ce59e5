"""What is measured and drawn of a run, whatever flew it: the metrics (formation error, separations,
clearances, recovery), the plots of one run, and the one figure toolkit every plot uses."""
