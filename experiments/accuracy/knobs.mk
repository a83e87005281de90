# Analysis-only knobs of the accuracy study (pipeline/accuracy.mk, docs/accuracy.md): no
# simulation of their own; the default point's bending files (every seed) are analysed again.
# Y_b smoothing: the Gaussian filter sd as a strain (granbeam-analyze --filter-strain). The default
# width is the one every other knob point is analysed with; the reference is the width the
# deviations are measured from (the filter has no "finest" value: the default).
ACC_FILTER_STRAINS := 0.001 0.002 0.004
ACC_FILTER_DEFAULT := 0.002
ACC_FILTER_REFERENCE := 0.002
