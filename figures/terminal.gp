# call "figures/terminal.gp" FORMAT NAME: sets the cairo terminal (W x H cm) and the output file.
if (ARG1 eq "pdf") {
  set terminal pdfcairo enhanced color font FONT.",".FONTSIZE size W cm, H cm
} else {
  set terminal pngcairo enhanced color font FONT.",".FONTSIZE size W * 300 / 2.54, H * 300 / 2.54 fontscale 3.0 linewidth 3.0
}
set output OUTDIR."/".ARG2.".".ARG1
# A partial sweep (make ONLY=<filter>, docs/pipeline.md): which cases the figure holds, bottom right.
if (exists("ONLY_NOTE")) { if (ONLY_NOTE ne "") { set label 99 ONLY_NOTE at screen 0.995, screen 0 right offset 0, 0.9 front noenhanced font ",5" tc rgb "#555555" } }
