# call "figures/terminal.gp" FORMAT NAME: sets the cairo terminal (W x H cm) and the output file.
if (ARG1 eq "pdf") {
  set terminal pdfcairo enhanced color font FONT.",".FONTSIZE size W cm, H cm
} else {
  set terminal pngcairo enhanced color font FONT.",".FONTSIZE size W * 300 / 2.54, H * 300 / 2.54 fontscale 3.0 linewidth 3.0
}
set output OUTDIR."/".ARG2.".".ARG1
