# scripts/terrain-demo's plot: the frame's log-average luminance and the adapted luminance the
# shim mapped it with, against time, over the sunward flight (docs/terrain.md "Under the
# shim"). gnuplot -e "data='DAT'; out='PNG'" adaptation.gnuplot, DAT with columns time,
# log-average, adapted (from HDRSHIM_STATS).
set terminal pngcairo size 900,420 font "sans,11"
set output out
set logscale y
set yrange [400:20000]  # room below the curves for the key
set grid
set key bottom left
set xlabel "time (s)"
set ylabel "luminance (cd/m^2)"
set title "hdrterrain under hdrshim: sunlit ridge, shadowed valley, towards the sun"
set arrow from 3,graph 0 to 3,graph 1 nohead dt 2 lc rgb "gray50"
set arrow from 5.5,graph 0 to 5.5,graph 1 nohead dt 2 lc rgb "gray50"
set arrow from 7.5,graph 0 to 7.5,graph 1 nohead dt 2 lc rgb "gray50"
set label "ridge, sun behind" at 0.2,graph 0.95
set label "down, turning" at 3.4,graph 0.95
set label "valley" at 5.9,graph 0.95
set label "up into the sun" at 7.8,graph 0.95
plot data using 1:2 with steps lw 2 title "frame log-average", \
     data using 1:3 with lines lw 2 title "adapted luminance (tau up 0.1 s, down 0.4 s)"
