"""The course: plots and figures, the slider callbacks, animations, and the paper's four
examples (runs, figures, the calibrated and predicted numbers)."""
