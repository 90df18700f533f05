# The demo's plot: the frame's log-average luminance and the adapted luminance the tone
# mapping used, against time. gnuplot -e "data='DAT'; out='PNG'" adaptation.gnuplot, DAT with
# columns time, log-average, adapted (from HDRSHIM_STATS).
set terminal pngcairo size 900,420 font "sans,11"
set output out
set logscale y
set grid
set key top right
set xlabel "time (s)"
set ylabel "luminance (scene units)"
set title "hdrshim: time-dependent adaptation while the camera moves indoors"
plot data using 1:2 with steps lw 2 title "frame log-average", \
     data using 1:3 with lines lw 2 title "adapted luminance (tau up 0.1 s, down 0.4 s)"
