# E_b (a) and Y_b (b) over mu_p x E_p for protocol A (paper fig:heatmapElasticModulusProtA). Table: beam_properties_A.dat
# (granbeam-analyze beam-properties: column 1 E_p, 3 mu_p, 6 E_b, 8 Y_b).
PROTOCOL = "A"
load "figures/heatmap.gp"
