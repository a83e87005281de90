# E_b (a) and Y_b (b) over mu_p x E_p for protocol B (paper fig:heatmapElasticModulusProtB). Table: beam_properties_B.dat
# (granbeam-analyze beam-properties: column 1 E_p, 3 mu_p, 6 E_b, 8 Y_b).
PROTOCOL = "B"
load "figures/heatmap.gp"
